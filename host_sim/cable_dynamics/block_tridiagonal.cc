#include "cable_dynamics/block_tridiagonal.h"

namespace cdpr::cable_dynamics {

bool SolveBlockTridiagonal(std::vector<Eigen::Matrix3d> diagonal, std::vector<Eigen::Matrix3d> upper,
                           std::vector<Eigen::Vector3d>* rhs) {
  std::vector<Eigen::Vector3d>& x = *rhs;
  const size_t n = diagonal.size();
  Eigen::Matrix3d lower = Eigen::Matrix3d::Zero();  // the transpose of the original upper[i - 1]
  for (size_t i = 0; i < n; ++i) {
    if (i > 0) {
      // Eliminate the lower block with the previous, already reduced row.
      diagonal[i] -= lower * upper[i - 1];
      x[i] -= lower * x[i - 1];
    }
    if (i + 1 < n) lower = upper[i].transpose();
    const Eigen::LDLT<Eigen::Matrix3d> pivot(diagonal[i]);
    if (pivot.info() != Eigen::Success || !(pivot.vectorD().minCoeff() > 0.0)) return false;
    x[i] = pivot.solve(x[i]);
    if (i + 1 < n) upper[i] = pivot.solve(upper[i]);
  }
  for (size_t i = n - 1; i-- > 0;) x[i] -= upper[i] * x[i + 1];
  return true;
}

}  // namespace cdpr::cable_dynamics
