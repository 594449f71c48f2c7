#include "cable_dynamics/lumped_cable.h"

#include <cmath>
#include <sstream>

#include "cable_dynamics/static_solve.h"
#include "implicit_step.h"

namespace cdpr::cable_dynamics {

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
  std::vector<double> masses(positions_m_.size());
  for (size_t i = 0; i < masses.size(); ++i) masses[i] = node_mass_kg(static_cast<int>(i));
  // A feed longer than the first segment (a length set far from the last one, split on the way) has no
  // start within that segment: then it is taken as set at the step's start.
  const double first_m = segment_lengths_m_.front();
  const double feed_m = first_m - paid_out_since_step_m_ > 0.0 ? paid_out_since_step_m_ : 0.0;
  velocities_m_per_s_.front() = MaterialVelocityAtA(feed_m / dt_s);
  paid_out_since_step_m_ = 0.0;
  ChainState state{positions_m_, velocities_m_per_s_};
  if (!StepOrHalve(masses, dt_s, end_b_next, Feed{first_m, feed_m}, 0, &state)) {
    std::ostringstream s;
    s << "t = " << time_s_ << " s: the implicit step did not converge, even in steps of dt / " << (1 << kMaxHalvings);
    return s.str();
  }
  positions_m_ = state.positions_m;
  velocities_m_per_s_ = state.velocities_m_per_s;
  time_s_ += dt_s;
  return "";
}

// The drum's feed is prescribed like end B's motion: the first segment's unstrained length is taken at
// theta of its way over the step, where the forces are. Taken at the step's end instead, it leads the
// nodes by (1 - theta) of the step's feed, a strain error of (1 - theta) feed / L0 in the segment at A
// (about 120 N at 0.4 m/s on CoGiRo's cable just after a split, 0.36 m, falling as the segment grows), which
// steps at every split and merge (LumpedCable.FeedingAtASteadyRateKeepsTheTensionThroughSplitsAndMerges).
// Newton rarely fails (a cable snapping taut from far slack within one step); then the step is done as two
// halves, end B and the feed taken half way linearly, down to dt / 2^kMaxHalvings.
bool LumpedCable::StepOrHalve(const std::vector<double>& masses, double dt_s, const EndState& end_b_next,
                              const Feed& feed, int depth, ChainState* state) const {
  std::vector<double> lengths = segment_lengths_m_;
  lengths.front() = feed.first_segment_at_end_m - (1.0 - kTheta) * feed.over_step_m;
  if (ImplicitStep(cable_, lengths, masses, dt_s, end_b_next, state)) return true;
  if (depth >= kMaxHalvings) return false;
  EndState middle;
  middle.position_m = 0.5 * (state->positions_m.back() + end_b_next.position_m);
  middle.velocity_m_per_s = 0.5 * (state->velocities_m_per_s.back() + end_b_next.velocity_m_per_s);
  const Feed half{feed.first_segment_at_end_m - 0.5 * feed.over_step_m, 0.5 * feed.over_step_m};
  ChainState trial = *state;
  if (!StepOrHalve(masses, 0.5 * dt_s, middle, half, depth + 1, &trial)) return false;
  if (!StepOrHalve(masses, 0.5 * dt_s, end_b_next, Feed{feed.first_segment_at_end_m, half.over_step_m}, depth + 1,
                   &trial))
    return false;
  *state = trial;
  return true;
}

// Node 0 stays at A, but the cable's material passes through it at the drum's feed rate: pay-out moves it
// along the first segment toward node 1 at that rate times the segment's stretch. As node 0's velocity it
// makes the first segment's Kelvin-Voigt term see the material's strain rate, l' / L0 - l L0' / L0^2, instead
// of taking the feed for stretching (that shifts node 1 off its place, and each split then steps the tension
// at A by 12 N at 0.4 m/s), and it gives a node inserted near A the material's velocity there.
Eigen::Vector3d LumpedCable::MaterialVelocityAtA(double feed_rate_m_per_s) const {
  const Eigen::Vector3d chord = positions_m_[1] - positions_m_[0];
  const double stretched_m = chord.norm();
  if (!(stretched_m > 0.0)) return Eigen::Vector3d::Zero();
  return feed_rate_m_per_s * (stretched_m / segment_lengths_m_.front()) * (chord / stretched_m);
}

std::string LumpedCable::SetUnstrainedLength(double unstrained_length_m) {
  // Worked on copies, so that a refused length leaves the cable as it was.
  std::vector<double> lengths = segment_lengths_m_;
  std::vector<Eigen::Vector3d> positions = positions_m_, velocities = velocities_m_per_s_;
  // The feed not yet stepped: the chord at A still has the strain of the first segment without it.
  const double pending_m = paid_out_since_step_m_ + unstrained_length_m - this->unstrained_length_m();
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
  // Split while it is long: a new node one nominal length from node 1, on the straight segment, where the
  // chord's strain puts it (the first segment less the pending feed, which stays in the new first segment);
  // a feed longer than that is taken as done.
  while (lengths.front() > 1.5 * nominal_segment_length_m_) {
    const double stepped_m = lengths.front() - pending_m;
    const double fraction =
        nominal_segment_length_m_ / (stepped_m > nominal_segment_length_m_ ? stepped_m : lengths.front());
    positions.insert(positions.begin() + 1, positions[1] + fraction * (positions[0] - positions[1]));
    velocities.insert(velocities.begin() + 1, velocities[1] + fraction * (velocities[0] - velocities[1]));
    lengths.front() -= nominal_segment_length_m_;
    lengths.insert(lengths.begin() + 1, nominal_segment_length_m_);
  }
  paid_out_since_step_m_ = pending_m;
  segment_lengths_m_ = lengths;
  positions_m_ = positions;
  velocities_m_per_s_ = velocities;
  return "";
}

}  // namespace cdpr::cable_dynamics
