#include "implicit_step.h"

#include <algorithm>
#include <cmath>

#include "cable_dynamics/block_tridiagonal.h"
#include "cable_dynamics/segment.h"

namespace cdpr::cable_dynamics {

namespace {

constexpr int kMaxIterations = 30;
// Newton stops when the velocity residual (force residual over node mass, times nothing: m/s) is below this:
// a position error of dt * 1e-9 m per step, far below anything the tests or the plant resolve.
constexpr double kVelocityToleranceMPerS = 1e-9;

bool AllFinite(const std::vector<Eigen::Vector3d>& v) {
  return std::all_of(v.begin(), v.end(), [](const Eigen::Vector3d& x) { return x.allFinite(); });
}

}  // namespace

bool ImplicitStep(const CableParameters& cable, const std::vector<double>& segment_lengths_m,
                  const std::vector<double>& node_masses_kg, double dt_s, const EndState& end_b_next,
                  ChainState* state) {
  const std::vector<Eigen::Vector3d>& x = state->positions_m;
  const std::vector<Eigen::Vector3d>& v = state->velocities_m_per_s;
  const int n = static_cast<int>(segment_lengths_m.size());
  const int free_count = n - 1;        // nodes 1..n-1
  const double a = kTheta * dt_s;      // on D
  const double b = kTheta * a * dt_s;  // on K: theta^2 dt^2
  const Eigen::Vector3d gravity(0.0, 0.0, -cable.gravity_m_per_s2);

  std::vector<Eigen::Vector3d> dv(n + 1, Eigen::Vector3d::Zero());
  dv[n] = end_b_next.velocity_m_per_s - v[n];
  std::vector<Eigen::Vector3d> x_theta(n + 1), v_theta(n + 1);
  std::vector<SegmentLoad> loads(n);
  std::vector<Eigen::Matrix3d> diagonal(free_count), upper(free_count - 1);
  std::vector<Eigen::Vector3d> correction(free_count);
  bool converged = false;
  for (int iteration = 0; iteration <= kMaxIterations && !converged; ++iteration) {
    x_theta[0] = x[0];
    v_theta[0] = v[0];
    for (int i = 1; i <= n; ++i) {
      // End B: theta of its prescribed way; the free nodes: x + theta dt (v + theta dv).
      x_theta[i] = i < n ? Eigen::Vector3d(x[i] + a * (v[i] + kTheta * dv[i]))
                         : Eigen::Vector3d(x[n] + kTheta * (end_b_next.position_m - x[n]));
      v_theta[i] = v[i] + kTheta * dv[i];
    }
    for (int s = 0; s < n; ++s) {
      loads[s] = EvaluateSegment(cable, segment_lengths_m[s], x_theta[s], x_theta[s + 1], v_theta[s], v_theta[s + 1]);
    }
    double largest_residual = 0.0;
    for (int k = 0; k < free_count; ++k) {
      const int i = k + 1;
      const SegmentLoad& left = loads[i - 1];  // nodes i-1, i
      const SegmentLoad& right = loads[i];     // nodes i, i+1
      const Eigen::Vector3d force = node_masses_kg[i] * gravity - left.tension_n * left.unit +
                                    right.tension_n * right.unit + 0.5 * (left.drag_n + right.drag_n);
      correction[k] = dt_s * force - node_masses_kg[i] * dv[i];  // -residual
      largest_residual = std::max(largest_residual, correction[k].norm() / node_masses_kg[i]);
      diagonal[k] = node_masses_kg[i] * Eigen::Matrix3d::Identity() +
                    a * (left.damping_n_s_per_m + right.damping_n_s_per_m) +
                    b * (left.stiffness_n_per_m + right.stiffness_n_per_m);
      if (k + 1 < free_count) upper[k] = -(a * right.damping_n_s_per_m + b * right.stiffness_n_per_m);
    }
    if (!std::isfinite(largest_residual)) return false;
    if (largest_residual <= kVelocityToleranceMPerS) {
      converged = true;
      break;
    }
    if (!SolveBlockTridiagonal(diagonal, upper, &correction)) return false;
    for (int k = 0; k < free_count; ++k) dv[k + 1] += correction[k];
  }
  if (!converged) return false;

  ChainState next = *state;
  for (int i = 1; i < n; ++i) {
    next.positions_m[i] += dt_s * (v[i] + kTheta * dv[i]);
    next.velocities_m_per_s[i] += dv[i];
  }
  next.positions_m[n] = end_b_next.position_m;
  next.velocities_m_per_s[n] = end_b_next.velocity_m_per_s;
  if (!AllFinite(next.positions_m) || !AllFinite(next.velocities_m_per_s)) return false;
  *state = next;
  return true;
}

}  // namespace cdpr::cable_dynamics
