#include "cable_dynamics/static_solve.h"

#include <cmath>
#include <sstream>

#include "catenary/catenary.h"

namespace cdpr::cable_dynamics {

namespace {

constexpr int kMaxIterations = 50;

struct PlaneGeometry {
  Eigen::Vector3d horizontal;  // unit, from A toward B
  double span_m;
  double height_m;
};

// The tension vectors (horizontal, vertical) of every segment for a first-segment tension t0, the sum of the
// stretched segments, and its Jacobian d(sum)/d(t0).
struct Shot {
  std::vector<Eigen::Vector2d> tension_n;
  Eigen::Vector2d reach_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Zero();
  bool finite = true;
};

Shot Shoot(const CableParameters& cable, const std::vector<double>& lengths, const Eigen::Vector2d& t0) {
  Shot shot;
  Eigen::Vector2d t = t0;
  const double compliance = 1.0 / cable.axial_stiffness_n;
  for (size_t s = 0; s < lengths.size(); ++s) {
    if (s > 0) t.y() += 0.5 * cable.weight_per_length_n_per_m * (lengths[s - 1] + lengths[s]);
    const double magnitude = t.norm();
    if (!(magnitude > 0.0) || !std::isfinite(magnitude)) {
      shot.finite = false;
      return shot;
    }
    const Eigen::Vector2d unit = t / magnitude;
    shot.tension_n.push_back(t);
    shot.reach_m += lengths[s] * (unit + compliance * t);
    shot.jacobian += lengths[s] * ((Eigen::Matrix2d::Identity() - unit * unit.transpose()) / magnitude +
                                   compliance * Eigen::Matrix2d::Identity());
  }
  return shot;
}

// The exact catenary's force on A, moved to the first segment's middle (add the weight of node 0).
Eigen::Vector2d CatenaryStart(const CableParameters& cable, const PlaneGeometry& g, double total_length_m,
                              double first_length_m) {
  catenary::CatenarySolution<double> exact;
  const catenary::Status status =
      catenary::SolveForward<double>({g.span_m, g.height_m}, total_length_m,
                                     {cable.weight_per_length_n_per_m, cable.axial_stiffness_n}, nullptr, &exact);
  if (status != catenary::Status::kOk) {
    // A cable shorter than the chord: start from its straight stretch.
    const double chord = std::hypot(g.span_m, g.height_m);
    const double tension = cable.axial_stiffness_n * std::max(chord / total_length_m - 1.0, 1e-6);
    return Eigen::Vector2d(g.span_m, g.height_m) * (tension / chord);
  }
  return {exact.horizontal_force_n, exact.vertical_force_a_n + 0.5 * cable.weight_per_length_n_per_m * first_length_m};
}

}  // namespace

std::string SolveStatic(const CableParameters& cable, const Eigen::Vector3d& end_a_m, const Eigen::Vector3d& end_b_m,
                        const std::vector<double>& segment_unstrained_lengths_m, StaticShape* out) {
  if (std::string bad = Validate(cable); !bad.empty()) return bad;
  if (segment_unstrained_lengths_m.empty()) return "segment count = 0: must be >= 1";
  double total_length_m = 0.0;
  for (double l : segment_unstrained_lengths_m) {
    if (!(std::isfinite(l) && l > 0.0)) {
      std::ostringstream s;
      s << "segment unstrained length = " << l << " m: must be finite and > 0";
      return s.str();
    }
    total_length_m += l;
  }
  const Eigen::Vector3d chord = end_b_m - end_a_m;
  PlaneGeometry g;
  g.span_m = std::hypot(chord.x(), chord.y());
  g.height_m = chord.z();
  if (!std::isfinite(chord.norm()) || !(g.span_m > 1e-9 * std::max(1.0, chord.norm()))) {
    std::ostringstream s;
    s << "horizontal distance between the ends = " << g.span_m << " m: must be > 0";
    return s.str();
  }
  g.horizontal = Eigen::Vector3d(chord.x(), chord.y(), 0.0) / g.span_m;

  Eigen::Vector2d t0 = CatenaryStart(cable, g, total_length_m, segment_unstrained_lengths_m.front());
  const Eigen::Vector2d target(g.span_m, g.height_m);
  const double tolerance_m = 1e-13 * chord.norm();
  Shot shot = Shoot(cable, segment_unstrained_lengths_m, t0);
  int iterations = 0;
  while (true) {
    if (!shot.finite) return "static solve: a segment lost all tension (no equilibrium found)";
    const Eigen::Vector2d residual = shot.reach_m - target;
    if (residual.norm() <= tolerance_m) break;
    if (++iterations > kMaxIterations) return "static solve: not converged";
    const Eigen::Vector2d step = shot.jacobian.ldlt().solve(-residual);
    // Halve the step until the miss shrinks (a full Newton step can overshoot into a slack cable).
    double fraction = 1.0;
    Shot trial = Shoot(cable, segment_unstrained_lengths_m, t0 + step);
    while (fraction > 1e-6 && (!trial.finite || (trial.reach_m - target).norm() >= residual.norm())) {
      fraction *= 0.5;
      trial = Shoot(cable, segment_unstrained_lengths_m, t0 + fraction * step);
    }
    if (!trial.finite) return "static solve: a segment lost all tension (no equilibrium found)";
    if ((trial.reach_m - target).norm() >= residual.norm()) break;  // at the rounding floor
    t0 += fraction * step;
    shot = trial;
  }

  StaticShape shape;
  shape.iterations = iterations;
  const double compliance = 1.0 / cable.axial_stiffness_n;
  Eigen::Vector3d position = end_a_m;
  shape.node_positions_m.push_back(position);
  auto to_world = [&](const Eigen::Vector2d& v) -> Eigen::Vector3d {
    return v.x() * g.horizontal + v.y() * Eigen::Vector3d::UnitZ();
  };
  const size_t n = segment_unstrained_lengths_m.size();
  for (size_t s = 0; s < n; ++s) {
    const Eigen::Vector2d& t = shot.tension_n[s];
    position += to_world(segment_unstrained_lengths_m[s] * (t / t.norm() + compliance * t));
    shape.node_positions_m.push_back(position);
    shape.segment_tension_n.push_back(t.norm());
  }
  shape.node_positions_m.back() = end_b_m;  // the residual is below the tolerance; B is where it was asked
  const double w = cable.weight_per_length_n_per_m;
  // The end nodes' half-segment weights hang on the supports.
  shape.force_on_end_a_n =
      to_world(shot.tension_n.front()) - 0.5 * w * segment_unstrained_lengths_m.front() * Eigen::Vector3d::UnitZ();
  shape.force_on_end_b_n =
      -to_world(shot.tension_n.back()) - 0.5 * w * segment_unstrained_lengths_m.back() * Eigen::Vector3d::UnitZ();
  *out = shape;
  return "";
}

}  // namespace cdpr::cable_dynamics
