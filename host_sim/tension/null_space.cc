#include "null_space.h"

#include <Eigen/QR>

namespace cdpr::tension {

namespace {
using TransposedWrenchMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxCables, robot::kMaxDof>;
// A pivot below this fraction of the largest one counts as zero: W's columns are unit-force wrenches of
// order 1 (forces) to 10 (moments, m), so 1e-10 is far above rounding and far below any usable pose.
constexpr double kRankTolerance = 1e-10;
}  // namespace

Status DecomposeWrenchEquation(const WrenchMatrix& w, const Wrench& rhs, NullSpaceForm* out, std::string* error) {
  const int n = static_cast<int>(w.rows());
  const int m = static_cast<int>(w.cols());
  // W^T P = Q R (column pivoting on W^T = row pivoting of W) reveals the rank and gives ker W as the trailing
  // columns of Q.
  const Eigen::ColPivHouseholderQR<TransposedWrenchMatrix> qr(w.transpose());
  const auto& r = qr.matrixQR();
  const double largest = std::abs(r(0, 0));
  const double smallest = std::abs(r(n - 1, n - 1));
  if (!(smallest > kRankTolerance * largest)) {
    if (error != nullptr) {
      *error =
          "wrench matrix rank below " + std::to_string(n) + " (pivot ratio " + std::to_string(smallest / largest) + ")";
    }
    return Status::kSingularWrenchMatrix;
  }
  NullBasis q = qr.householderQ();
  // W = P R^T Q^T, so W t = y means R1^T (Q1^T t) = P^T y; the minimum-norm t has no Q2 part.
  Wrench permuted = qr.colsPermutation().transpose() * rhs;
  r.topLeftCorner(n, n).transpose().triangularView<Eigen::Lower>().solveInPlace(permuted);
  out->redundancy = m - n;
  out->particular = q.leftCols(n) * permuted;
  out->basis = q.rightCols(m - n);
  return Status::kOk;
}

}  // namespace cdpr::tension
