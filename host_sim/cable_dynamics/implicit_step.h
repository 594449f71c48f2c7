// One step of the generalised midpoint rule (theta = kTheta) for the free nodes of a lumped cable, solved by
// Newton: the state the forces are taken at is x_theta = x + theta dt (v + theta dv), v_theta = v + theta dv
// (end B at theta of its way to its next state), and Newton drives M dv - dt F(x_theta, v_theta) to zero with
// the Jacobian M - theta dt D - theta^2 dt^2 K (symmetric positive definite, block tridiagonal). The first
// iteration is the linearly implicit step; the further ones settle which segments are taut at the step's
// state, which a single linearisation misjudges when a slack segment snaps taut within the step.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "cable_dynamics/cable_parameters.h"
#include "cable_dynamics/lumped_cable.h"

namespace cdpr::cable_dynamics {

struct ChainState {
  std::vector<Eigen::Vector3d> positions_m;  // node 0 (end A, fixed) .. node n (end B)
  std::vector<Eigen::Vector3d> velocities_m_per_s;
};

// Advances state by dt_s; false (state unchanged) if Newton does not converge or the result is not finite.
bool ImplicitStep(const CableParameters& cable, const std::vector<double>& segment_lengths_m,
                  const std::vector<double>& node_masses_kg, double dt_s, const EndState& end_b_next,
                  ChainState* state);

}  // namespace cdpr::cable_dynamics
