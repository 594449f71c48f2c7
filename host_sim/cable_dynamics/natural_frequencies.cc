#include "cable_dynamics/natural_frequencies.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace cdpr::cable_dynamics {

std::string ComputeNaturalFrequencies(const LumpedCable& cable, NaturalFrequencies* out) {
  const int n = cable.segment_count();
  const Eigen::Index free_count = n - 1;
  const auto& x = cable.node_positions_m();
  const Eigen::Vector3d chord = x[n] - x[0];
  Eigen::Vector3d across_plane = chord.cross(Eigen::Vector3d::UnitZ());
  if (!(across_plane.norm() > 1e-9 * chord.norm())) return "natural frequencies: A and B on one vertical";
  across_plane.normalize();
  const Eigen::Vector3d in_plane_normal = across_plane.cross(chord.normalized());

  // K = -dF/dx over the free nodes: each segment adds its block to both nodes' diagonals, minus it off them.
  Eigen::MatrixXd stiffness = Eigen::MatrixXd::Zero(3 * free_count, 3 * free_count);
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(3 * free_count, 3 * free_count);
  for (Eigen::Index s = 0; s < n; ++s) {
    const Eigen::Matrix3d k = cable.segment_load(static_cast<int>(s)).stiffness_n_per_m;
    const Eigen::Index first = s - 1, second = s;  // free indices of nodes s, s + 1
    if (first >= 0) stiffness.block<3, 3>(3 * first, 3 * first) += k;
    if (second < free_count) stiffness.block<3, 3>(3 * second, 3 * second) += k;
    if (first >= 0 && second < free_count) {
      stiffness.block<3, 3>(3 * first, 3 * second) -= k;
      stiffness.block<3, 3>(3 * second, 3 * first) -= k;
    }
  }
  for (Eigen::Index k = 0; k < free_count; ++k) {
    mass.block<3, 3>(3 * k, 3 * k) = cable.node_mass_kg(static_cast<int>(k + 1)) * Eigen::Matrix3d::Identity();
  }
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(stiffness, mass);
  if (solver.info() != Eigen::Success) return "natural frequencies: eigensolver failed";

  NaturalFrequencies f;
  bool have_out = false, have_symmetric = false, have_antisymmetric = false;
  for (Eigen::Index m = 0; m < 3 * free_count; ++m) {  // eigenvalues ascending
    const double omega_squared = solver.eigenvalues()(m);
    if (!(omega_squared > 0.0)) continue;
    const double hz = std::sqrt(omega_squared) / (2.0 * M_PI);
    const Eigen::VectorXd phi = solver.eigenvectors().col(m);
    double across = 0.0, total = 0.0, mirror = 0.0, normal_squared = 0.0;
    for (Eigen::Index k = 0; k < free_count; ++k) {
      const Eigen::Vector3d u = phi.segment<3>(3 * k);
      total += u.squaredNorm();
      across += std::pow(u.dot(across_plane), 2);
      // The free nodes k and free_count - 1 - k mirror each other about mid-span.
      const Eigen::Vector3d v = phi.segment<3>(3 * (free_count - 1 - k));
      mirror += u.dot(in_plane_normal) * v.dot(in_plane_normal);
      normal_squared += std::pow(u.dot(in_plane_normal), 2);
    }
    if (across > 0.5 * total) {
      if (!have_out) f.out_of_plane_hz = hz;
      have_out = true;
    } else if (normal_squared > 0.5 * total) {
      if (mirror > 0.0 && !have_symmetric) {
        f.in_plane_symmetric_hz = hz;
        have_symmetric = true;
      } else if (mirror < 0.0 && !have_antisymmetric) {
        f.in_plane_antisymmetric_hz = hz;
        have_antisymmetric = true;
      }
    }
    if (have_out && have_symmetric && have_antisymmetric) break;
  }
  if (!(have_out && have_symmetric && have_antisymmetric)) return "natural frequencies: a mode family not found";
  *out = f;
  return "";
}

}  // namespace cdpr::cable_dynamics
