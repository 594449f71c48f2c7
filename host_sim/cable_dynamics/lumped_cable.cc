#include "cable_dynamics/lumped_cable.h"

#include <cmath>
#include <sstream>

#include "cable_dynamics/block_tridiagonal.h"
#include "cable_dynamics/static_solve.h"

namespace cdpr::cable_dynamics {

namespace {

bool AllFinite(const std::vector<Eigen::Vector3d>& v) {
  for (const Eigen::Vector3d& x : v) {
    if (!x.allFinite()) return false;
  }
  return true;
}

}  // namespace

std::string LumpedCable::Create(const CableParameters& cable, const Eigen::Vector3d& end_a_m,
                                const Eigen::Vector3d& end_b_m, double unstrained_length_m, int segment_count,
                                LumpedCable* out) {
  if (segment_count < 2) {
    std::ostringstream s;
    s << "segment count = " << segment_count << ": must be >= 2";
    return s.str();
  }
  if (!(std::isfinite(unstrained_length_m) && unstrained_length_m > 0.0)) {
    std::ostringstream s;
    s << "unstrained length = " << unstrained_length_m << " m: must be finite and > 0";
    return s.str();
  }
  const std::vector<double> lengths(segment_count, unstrained_length_m / segment_count);
  StaticShape shape;
  if (std::string bad = SolveStatic(cable, end_a_m, end_b_m, lengths, &shape); !bad.empty()) return bad;
  LumpedCable c;
  c.cable_ = cable;
  c.nominal_segment_length_m_ = lengths.front();
  c.segment_lengths_m_ = lengths;
  c.positions_m_ = shape.node_positions_m;
  c.velocities_m_per_s_.assign(c.positions_m_.size(), Eigen::Vector3d::Zero());
  *out = c;
  return "";
}

double LumpedCable::unstrained_length_m() const {
  double total = 0.0;
  for (double l : segment_lengths_m_) total += l;
  return total;
}

double LumpedCable::node_mass_kg(int node) const {
  const int n = segment_count();
  const double left = node > 0 ? segment_lengths_m_[node - 1] : 0.0;
  const double right = node < n ? segment_lengths_m_[node] : 0.0;
  return 0.5 * (left + right) * cable_.weight_per_length_n_per_m / cable_.gravity_m_per_s2;
}

SegmentLoad LumpedCable::segment_load(int segment) const {
  return EvaluateSegment(cable_, segment_lengths_m_[segment], positions_m_[segment], positions_m_[segment + 1],
                         velocities_m_per_s_[segment], velocities_m_per_s_[segment + 1]);
}

Eigen::Vector3d LumpedCable::ForceOnEndA() const {
  const SegmentLoad s = segment_load(0);
  return s.tension_n * s.unit + 0.5 * s.drag_n - node_mass_kg(0) * cable_.gravity_m_per_s2 * Eigen::Vector3d::UnitZ();
}

Eigen::Vector3d LumpedCable::ForceOnEndB() const {
  const int n = segment_count();
  const SegmentLoad s = segment_load(n - 1);
  return -s.tension_n * s.unit + 0.5 * s.drag_n - node_mass_kg(n) * cable_.gravity_m_per_s2 * Eigen::Vector3d::UnitZ();
}

std::string LumpedCable::Step(double dt_s, const EndState& end_b_next) {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) {
    std::ostringstream s;
    s << "time step = " << dt_s << " s: must be finite and > 0";
    return s.str();
  }
  if (!end_b_next.position_m.allFinite() || !end_b_next.velocity_m_per_s.allFinite()) {
    return "end B position or velocity: not finite";
  }
  const int n = segment_count();
  const int free_count = n - 1;  // nodes 1..n-1
  std::vector<SegmentLoad> loads(n);
  for (int s = 0; s < n; ++s) loads[s] = segment_load(s);

  const double a = kTheta * dt_s;      // on D
  const double b = kTheta * a * dt_s;  // on K: theta^2 dt^2
  const Eigen::Vector3d dx_b = end_b_next.position_m - positions_m_[n];
  const Eigen::Vector3d dv_b = end_b_next.velocity_m_per_s - velocities_m_per_s_[n];
  std::vector<Eigen::Matrix3d> diagonal(free_count), upper(free_count > 0 ? free_count - 1 : 0);
  std::vector<Eigen::Vector3d> rhs(free_count);
  for (int k = 0; k < free_count; ++k) {
    const int i = k + 1;
    const SegmentLoad& left = loads[i - 1];  // nodes i-1, i
    const SegmentLoad& right = loads[i];     // nodes i, i+1
    const double mass = node_mass_kg(i);
    Eigen::Vector3d force = -mass * cable_.gravity_m_per_s2 * Eigen::Vector3d::UnitZ() - left.tension_n * left.unit +
                            right.tension_n * right.unit + 0.5 * (left.drag_n + right.drag_n);
    // theta dt K v over the free nodes: each segment pulls node i by K (v_other - v_i), v_other of an end = 0
    // here (end B's own move enters below through dx_b, dv_b; end A does not move).
    const Eigen::Vector3d v_left = i - 1 >= 1 ? velocities_m_per_s_[i - 1] : Eigen::Vector3d::Zero();
    const Eigen::Vector3d v_right = i + 1 <= n - 1 ? velocities_m_per_s_[i + 1] : Eigen::Vector3d::Zero();
    const Eigen::Vector3d& v = velocities_m_per_s_[i];
    force += kTheta * dt_s * (left.stiffness_n_per_m * (v_left - v) + right.stiffness_n_per_m * (v_right - v));
    if (i == n - 1) force += kTheta * (right.stiffness_n_per_m * dx_b + right.damping_n_s_per_m * dv_b);
    rhs[k] = dt_s * force;
    diagonal[k] = mass * Eigen::Matrix3d::Identity() + a * (left.damping_n_s_per_m + right.damping_n_s_per_m) +
                  b * (left.stiffness_n_per_m + right.stiffness_n_per_m);
    if (k + 1 < free_count) upper[k] = -(a * right.damping_n_s_per_m + b * right.stiffness_n_per_m);
  }
  if (!SolveBlockTridiagonal(diagonal, upper, &rhs)) return "implicit step: singular matrix";
  std::vector<Eigen::Vector3d> positions = positions_m_, velocities = velocities_m_per_s_;
  for (int k = 0; k < free_count; ++k) {
    const int i = k + 1;
    positions[i] += dt_s * (velocities[i] + kTheta * rhs[k]);
    velocities[i] += rhs[k];
  }
  positions[n] = end_b_next.position_m;
  velocities[n] = end_b_next.velocity_m_per_s;
  if (!AllFinite(positions) || !AllFinite(velocities)) return "implicit step: the state became non-finite";
  positions_m_ = positions;
  velocities_m_per_s_ = velocities;
  time_s_ += dt_s;
  return "";
}

std::string LumpedCable::SetUnstrainedLength(double unstrained_length_m) {
  // Worked on copies, so that a refused length leaves the cable as it was.
  std::vector<double> lengths = segment_lengths_m_;
  std::vector<Eigen::Vector3d> positions = positions_m_, velocities = velocities_m_per_s_;
  double others_m = 0.0;
  for (size_t s = 1; s < lengths.size(); ++s) others_m += lengths[s];
  lengths.front() = unstrained_length_m - others_m;
  // Merge while the first segment is short (its node 1 disappears; node 2 becomes node 1).
  while (lengths.size() > 2 && lengths.front() < 0.5 * nominal_segment_length_m_) {
    lengths[1] += lengths[0];
    lengths.erase(lengths.begin());
    positions.erase(positions.begin() + 1);
    velocities.erase(velocities.begin() + 1);
  }
  if (!std::isfinite(unstrained_length_m) || !(lengths.front() > 0.0)) {
    std::ostringstream s;
    s << "unstrained length = " << unstrained_length_m << " m: must be finite and leave the cable 2 segments";
    return s.str();
  }
  // Split while it is long: a new node one nominal length from node 1, on the straight segment.
  while (lengths.front() > 1.5 * nominal_segment_length_m_) {
    const double fraction = nominal_segment_length_m_ / lengths.front();
    positions.insert(positions.begin() + 1, positions[1] + fraction * (positions[0] - positions[1]));
    velocities.insert(velocities.begin() + 1, velocities[1] + fraction * (velocities[0] - velocities[1]));
    lengths.front() -= nominal_segment_length_m_;
    lengths.insert(lengths.begin() + 1, nominal_segment_length_m_);
  }
  segment_lengths_m_ = lengths;
  positions_m_ = positions;
  velocities_m_per_s_ = velocities;
  return "";
}

}  // namespace cdpr::cable_dynamics
