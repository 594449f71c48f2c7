// The static equilibrium of the lumped cable itself (not of the continuous catenary): each node carries the
// weight of half of each neighbouring segment, each segment is straight with tension EA0 * strain. Solved
// by shooting from end A: the tension of the first segment is the unknown (two components in the vertical
// plane through A and B), every next segment's tension follows by adding the node's weight, and Newton
// drives the sum of the stretched segments onto B - A. The exact catenary's end force is the start.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "cable_dynamics/cable_parameters.h"

namespace cdpr::cable_dynamics {

struct StaticShape {
  std::vector<Eigen::Vector3d> node_positions_m;  // node 0 at end A, the last at end B
  std::vector<double> segment_tension_n;
  Eigen::Vector3d force_on_end_a_n = Eigen::Vector3d::Zero();  // by the cable on the support at A
  Eigen::Vector3d force_on_end_b_n = Eigen::Vector3d::Zero();  // by the cable on the body at B
  int iterations = 0;
};

// Needs a horizontal distance between A and B > 0 and every segment length > 0. "" on success, else a
// message naming the bad value (out is then unchanged).
std::string SolveStatic(const CableParameters& cable, const Eigen::Vector3d& end_a_m, const Eigen::Vector3d& end_b_m,
                        const std::vector<double>& segment_unstrained_lengths_m, StaticShape* out);

}  // namespace cdpr::cable_dynamics
