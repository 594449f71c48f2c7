#include "identifiability.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace cdpr::calibration::internal {

namespace {

constexpr int kNamedInDirection = 4;
constexpr int kCorrelationsReported = 5;

// Columns scaled to unit norm, so that singular values compare directions rather than units.
Eigen::VectorXd ColumnNorms(const Eigen::MatrixXd& j) {
  Eigen::VectorXd n = j.colwise().norm().transpose();
  return n;
}

std::string Format(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

}  // namespace

std::string UnseenDirection(const Eigen::MatrixXd& j, const std::vector<std::string>& names, double min_ratio) {
  const Eigen::VectorXd norms = ColumnNorms(j);
  for (int c = 0; c < norms.size(); ++c) {
    if (!(norms(c) > 0)) return "no measurement depends on " + names[static_cast<std::size_t>(c)];
  }
  const Eigen::MatrixXd scaled = j * norms.cwiseInverse().asDiagonal();
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  const double ratio = s(s.size() - 1) / s(0);
  if (ratio >= min_ratio) return "";
  const Eigen::VectorXd v = svd.matrixV().col(s.size() - 1);
  std::vector<int> order(static_cast<std::size_t>(v.size()));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return std::fabs(v(a)) > std::fabs(v(b)); });
  std::string list;
  for (int n = 0; n < kNamedInDirection && n < v.size(); ++n) {
    const int c = order[static_cast<std::size_t>(n)];
    list += (n ? ", " : "") + names[static_cast<std::size_t>(c)] + " (" + Format(v(c)) + ")";
  }
  return "the poses do not determine the combination " + list + "...: smallest / largest singular value " +
         Format(ratio) + " < " + Format(min_ratio) +
         "; hold at poses that differ in position and orientation across the workspace";
}

Eigen::VectorXd Leverages(const Eigen::MatrixXd& j) {
  const Eigen::VectorXd norms = ColumnNorms(j).cwiseMax(1e-300);
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(j * norms.cwiseInverse().asDiagonal(), Eigen::ComputeThinU);
  return svd.matrixU().rowwise().squaredNorm();
}

Identifiability Analyse(const Eigen::MatrixXd& j, const std::vector<std::string>& names, int cable_unknowns,
                        int cable_count, const int (*columns)[kCableSlots], const robot::Matrix3& basis,
                        int mass_column) {
  Identifiability id;
  id.exit_point_sigma_m.fill(robot::Vector3::Zero());
  const Eigen::VectorXd norms = ColumnNorms(j).cwiseMax(1e-300);
  const Eigen::MatrixXd scaled = j * norms.cwiseInverse().asDiagonal();
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  id.singular_values.assign(s.data(), s.data() + s.size());
  id.condition_number = s(0) / s(s.size() - 1);
  // Covariance of the unknowns: (J^T J)^-1 = D^-1 V S^-2 V^T D^-1 with D the column norms.
  const Eigen::MatrixXd vd = norms.cwiseInverse().asDiagonal() * svd.matrixV();
  const Eigen::MatrixXd covariance = vd * s.cwiseInverse().cwiseAbs2().asDiagonal() * vd.transpose();
  for (int i = 0; i < cable_count; ++i) {
    const std::size_t c = static_cast<std::size_t>(i);
    robot::Matrix3 local = robot::Matrix3::Zero();
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        if (columns[i][a] >= 0 && columns[i][b] >= 0) local(a, b) = covariance(columns[i][a], columns[i][b]);
      }
    }
    id.exit_point_sigma_m[c] = (basis * local * basis.transpose()).diagonal().cwiseMax(0).cwiseSqrt();
    id.encoder_zero_sigma_m[c] = std::sqrt(covariance(columns[i][3], columns[i][3]));
    const auto sigma = [&](int slot) {
      return columns[i][slot] >= 0 ? std::sqrt(covariance(columns[i][slot], columns[i][slot])) : 0.0;
    };
    id.axial_stiffness_factor_sigma[c] = sigma(4);
    id.tension_offset_sigma_n[c] = sigma(5);
    id.slope_offset_sigma_rad[c] = sigma(6);
    id.tension_gain_sigma[c] = sigma(7);
  }
  if (mass_column >= 0) id.carried_mass_factor_sigma = std::sqrt(covariance(mass_column, mass_column));
  std::vector<Correlation> all;
  for (int a = 0; a < cable_unknowns; ++a) {
    for (int b = a + 1; b < cable_unknowns; ++b) {
      const double rho = covariance(a, b) / std::sqrt(covariance(a, a) * covariance(b, b));
      all.push_back({names[static_cast<std::size_t>(a)], names[static_cast<std::size_t>(b)], rho});
    }
  }
  const std::size_t n = std::min<std::size_t>(kCorrelationsReported, all.size());
  std::partial_sort(
      all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n), all.end(),
      [](const Correlation& x, const Correlation& y) { return std::fabs(x.coefficient) > std::fabs(y.coefficient); });
  id.largest_correlations.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n));
  return id;
}

}  // namespace cdpr::calibration::internal
