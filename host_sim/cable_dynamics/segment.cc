#include "cable_dynamics/segment.h"

namespace cdpr::cable_dynamics {

SegmentLoad EvaluateSegment(const CableParameters& cable, double unstrained_length_m,
                            const Eigen::Vector3d& first_position_m, const Eigen::Vector3d& second_position_m,
                            const Eigen::Vector3d& first_velocity_m_per_s,
                            const Eigen::Vector3d& second_velocity_m_per_s) {
  SegmentLoad load;
  const Eigen::Vector3d chord = second_position_m - first_position_m;
  load.stretched_length_m = chord.norm();
  if (!(load.stretched_length_m > 0.0)) return load;
  load.unit = chord / load.stretched_length_m;
  const Eigen::Matrix3d along = load.unit * load.unit.transpose();

  // Drag on the segment's mean velocity across it (still air): 0.5 rho Cd d l |vn| vn.
  const Eigen::Vector3d mean_velocity = 0.5 * (first_velocity_m_per_s + second_velocity_m_per_s);
  const Eigen::Vector3d normal_velocity = mean_velocity - along * mean_velocity;
  load.drag_n = -0.5 * cable.air_density_kg_per_m3 * cable.drag_coefficient * cable.diameter_m *
                load.stretched_length_m * normal_velocity.norm() * normal_velocity;

  if (!(load.stretched_length_m > unstrained_length_m)) return load;  // slack: no tension, no damping
  const double strain = load.stretched_length_m / unstrained_length_m - 1.0;
  const double strain_rate_per_s =
      load.unit.dot(second_velocity_m_per_s - first_velocity_m_per_s) / unstrained_length_m;
  // The damping may not push: a segment shortening fast carries no less than nothing.
  load.tension_n = std::max(0.0, cable.axial_stiffness_n * strain + cable.internal_damping_n_s * strain_rate_per_s);
  const Eigen::Matrix3d across = Eigen::Matrix3d::Identity() - along;
  load.stiffness_n_per_m =
      cable.axial_stiffness_n / unstrained_length_m * along + load.tension_n / load.stretched_length_m * across;
  load.damping_n_s_per_m = cable.internal_damping_n_s / unstrained_length_m * along;
  return load;
}

}  // namespace cdpr::cable_dynamics
