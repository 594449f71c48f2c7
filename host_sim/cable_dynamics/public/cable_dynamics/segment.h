// One segment between two neighbouring nodes: its tension (elastic + Kelvin-Voigt, never compressive), its
// drag, and their derivatives for the implicit step and the modal analysis.
#pragma once

#include <Eigen/Dense>

#include "cable_dynamics/cable_parameters.h"

namespace cdpr::cable_dynamics {

struct SegmentLoad {
  Eigen::Vector3d unit = Eigen::Vector3d::Zero();  // from the first node to the second; zero if they coincide
  double stretched_length_m = 0.0;
  double tension_n = 0.0;  // >= 0: a slack segment carries nothing
  // d(force on the first node) / d(position of the second node): the material term EA0 / L0 along the
  // segment plus the geometric term T / l across it; zero when slack.
  Eigen::Matrix3d stiffness_n_per_m = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d damping_n_s_per_m = Eigen::Matrix3d::Zero();  // the same for the velocity of the second node
  Eigen::Vector3d drag_n = Eigen::Vector3d::Zero();             // on the whole segment; half goes to each node
};

SegmentLoad EvaluateSegment(const CableParameters& cable, double unstrained_length_m,
                            const Eigen::Vector3d& first_position_m, const Eigen::Vector3d& second_position_m,
                            const Eigen::Vector3d& first_velocity_m_per_s,
                            const Eigen::Vector3d& second_velocity_m_per_s);

}  // namespace cdpr::cable_dynamics
