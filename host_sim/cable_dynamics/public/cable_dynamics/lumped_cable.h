// A lumped-mass elastic cable: nodes 0..n joined by n straight segments, end A (node 0) at the drum's exit
// point, end B (node n) on the body. Each node carries half of each neighbouring segment's mass; segments
// pull with EA0 * strain plus Kelvin-Voigt damping and never push; gravity and air drag act on every segment.
//
// Integrator: the generalised midpoint rule (theta = 0.6) on the free nodes 1..n-1, solved by Newton
// (implicit_step.h): with the forces taken at x_theta = x + theta dt (v + theta dv), v_theta = v + theta dv,
//   M dv = dt F(x_theta, v_theta),   x += dt (v + theta dv),  v += dv,
// each iteration solving (M - theta dt D - theta^2 dt^2 K) ddv = -residual, K = dF/dx and D = dF/dv at
// x_theta (block tridiagonal, O(n)), until the velocity residual is below 1e-9 m/s; more iterations when a
// segment goes slack or snaps taut within the step (a single linearisation misjudges that and blows up), and
// two half steps if Newton still fails. For theta >= 1/2 the step is A-stable on the linearised cable, so dt
// is not bound by the stiff axial modes; an explicit scheme would need dt < 2 / omega_max =
// sqrt(m_node l / EA0) (0.35 ms for CoGiRo's cable on 20 segments, 0.84 ms for the camera robot's on 30). theta = 0.6
// damps those axial modes numerically (their amplification tends to (1 - theta) / theta = 0.67 per step) while the
// cable's low modes lose a damping ratio of about (theta - 1/2) omega dt (0.4 % at 6 Hz with dt = 1 ms). Accuracy, not
// stability, sets the step. The step used and checked against MoorDyn is 1 ms: statics exact, natural frequencies exact
// (the step does not enter the modal analysis), end-tension response within 3 % and 1.3 deg of MoorDyn's up to 2 Hz;
// near a lightly damped mode the numerical damping competes with the air drag, and 0.25 ms brings that to
// 0.2 % and 0.4 deg (docs/cable_dynamics.md).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "cable_dynamics/cable_parameters.h"
#include "cable_dynamics/segment.h"

namespace cdpr::cable_dynamics {

struct EndState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_m_per_s = Eigen::Vector3d::Zero();
};

inline constexpr double kTheta = 0.6;
inline constexpr int kMaxHalvings = 8;

struct ChainState;

class LumpedCable {
 public:
  // At rest in the lumped model's own static equilibrium (static_solve.h) between end_a_m and end_b_m, the
  // unstrained length split into segment_count equal segments (>= 2). "" on success, else a message naming
  // the bad value.
  static std::string Create(const CableParameters& cable, const Eigen::Vector3d& end_a_m,
                            const Eigen::Vector3d& end_b_m, double unstrained_length_m, int segment_count,
                            LumpedCable* out);

  // Advances by dt_s to the time where end B is end_b_next (end A stays where it is). The length paid out
  // since the last step (SetUnstrainedLength) is taken as fed through A at a constant rate over dt_s.
  std::string Step(double dt_s, const EndState& end_b_next);

  // The drum pays out (a longer length) or reels in: the cable between A and the first node is the one
  // that changes. A segment beyond 1.5 nominal lengths is split, one below 0.5 merged with its neighbour, so
  // the mesh stays near its nominal spacing. Node 0's velocity is the material's at A: the feed rate of the
  // last step along the first segment (its position stays at A).
  std::string SetUnstrainedLength(double unstrained_length_m);

  // The forces the cable exerts on its supports (the end node's weight and drag included; the end node's
  // inertia, half a segment's mass, belongs to the body it sits on).
  Eigen::Vector3d ForceOnEndA() const;
  Eigen::Vector3d ForceOnEndB() const;

  double time_s() const { return time_s_; }
  double unstrained_length_m() const;
  int segment_count() const { return static_cast<int>(segment_lengths_m_.size()); }
  const std::vector<Eigen::Vector3d>& node_positions_m() const { return positions_m_; }
  const std::vector<Eigen::Vector3d>& node_velocities_m_per_s() const { return velocities_m_per_s_; }
  const std::vector<double>& segment_unstrained_lengths_m() const { return segment_lengths_m_; }
  double node_mass_kg(int node) const;
  const CableParameters& parameters() const { return cable_; }
  SegmentLoad segment_load(int segment) const;

 private:
  // The first segment's unstrained length at the end of a (sub)step and the drum's feed over it.
  struct Feed {
    double first_segment_at_end_m;
    double over_step_m;
  };
  Eigen::Vector3d MaterialVelocityAtA(double feed_rate_m_per_s) const;
  bool StepOrHalve(const std::vector<double>& masses, double dt_s, const EndState& end_b_next, const Feed& feed,
                   int depth, ChainState* state) const;

  CableParameters cable_;
  double nominal_segment_length_m_ = 0.0;
  double time_s_ = 0.0;
  std::vector<double> segment_lengths_m_;
  std::vector<Eigen::Vector3d> positions_m_;
  std::vector<Eigen::Vector3d> velocities_m_per_s_;
  double paid_out_since_step_m_ = 0.0;  // by SetUnstrainedLength since the last Step
};

}  // namespace cdpr::cable_dynamics
