#include "sim/self_calibration_run.h"

#include <algorithm>
#include <cmath>

#include "calibration/pose_selection.h"
#include "calibration/robot_file.h"
#include "protocol/frames.h"
#include "sim/random.h"
#include "sim/run_setup.h"

namespace cdpr::sim {
namespace {

namespace cal = calibration;
using protocol::WinchState;

std::int64_t Ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

// The feedback frame's steps (protocol WinchFeedback: 10 um, 0.1 N, 0.2 mrad) as uniform noise beside the
// sensors' own, each averaged over `samples` exchanges; the encoder's reading does not move in a hold, so its
// quantum and the frame's step are not averaged down.
cal::SensorNoise HoldNoise(const Scenario& s, const robot::RobotModel& file, int samples) {
  const double n = std::sqrt(static_cast<double>(std::max(1, samples)));
  const double quantum_m = 2 * M_PI * file.winch.drum_radius_m / 65536;
  return cal::SensorNoise{std::hypot(s.sensors.tension.noise_stddev, 0.1 / std::sqrt(12.0)) / n,
                          std::hypot(s.sensors.slope.noise_stddev, 2e-4 / std::sqrt(12.0)) / n,
                          std::hypot(quantum_m, 1e-5) / std::sqrt(12.0)};
}

// `body`: what the coordinator plans with (the solver finds its mass's factor when it solves the gains).
cal::CalibrationOptions SolverOptions(const SelfCalibrationConfig& c, const robot::MassProperties& body) {
  cal::CalibrationOptions o;
  o.max_iterations = c.max_iterations;
  o.solve_sensor_offsets = c.solve_sensor_offsets;
  o.solve_gauge_gains = c.solve_gauge_gains;
  o.carried_body = body;
  return o;
}

std::vector<CalibrationHold> HoldsAt(const std::vector<robot::Pose>& poses) {
  std::vector<CalibrationHold> holds(poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) holds[k].commanded = poses[k];
  return holds;
}

}  // namespace

bool SelfCalibrationRun::Prepare(Scenario* scenario, const robot::RobotModel& file, const std::string& robot_path,
                                 const winch::WinchConfig& shared, const std::string& out_dir, std::string* error) {
  config_ = scenario->self_calibration;
  file_ = file;
  m_ = file.cable_count;
  robot_path_ = robot_path;
  out_dir_ = out_dir;
  shared_ = shared;
  body_ = file.platform;
  body_.mass_kg = scenario->mass_kg;
  // The design sees the robot file and the planned mass only, never the plant.
  const int samples = static_cast<int>(std::floor((config_.hold_s - config_.settle_s) * scenario->exchange_rate_hz));
  design_noise_ = HoldNoise(*scenario, file, samples);
  const cal::CandidateGrid grid{config_.candidate_box_lo, config_.candidate_box_hi, config_.candidate_grid,
                                config_.candidate_tilt_deg * M_PI / 180, config_.tension_margin_n};
  robot::MassProperties heaviest = body_;
  heaviest.mass_kg *= config_.candidate_mass_factor_max;
  std::vector<robot::Pose> candidates = cal::FeasibleCandidates(file, body_, grid);
  if (config_.candidate_mass_factor_max > 1) {
    // Those the heaviest carried mass can hold too (the same grid: equal poses are equal to the bit).
    const std::vector<robot::Pose> heavy = cal::FeasibleCandidates(file, heaviest, grid);
    const auto not_held_when_heavy = [&](const robot::Pose& p) {
      return std::none_of(heavy.begin(), heavy.end(), [&](const robot::Pose& h) {
        return h.position_m == p.position_m && h.rotation == p.rotation;
      });
    };
    candidates.erase(std::remove_if(candidates.begin(), candidates.end(), not_held_when_heavy), candidates.end());
  }
  feasible_candidates_ = candidates.size();
  cal::PoseSelection selection;
  cal::StaticErrorDesign static_error;
  if (config_.design_for_static_error) {
    static_error.working_poses = cal::ObservabilityPoses(file, config_.held_out_box_lo, config_.held_out_box_hi, 0.0);
  }
  if (!cal::SelectPoses(file, body_, candidates, config_.poses, design_noise_, SolverOptions(config_, body_),
                        &selection, error, static_error)) {
    *error = "self_calibration: choosing " + std::to_string(config_.poses) + " poses: " + *error;
    return false;
  }
  holds_ = HoldsAt(NearestNeighbourTour(selection.poses));
  const std::vector<robot::Pose> held_out = NearestNeighbourTour(
      cal::HeldOutPoses(file, config_.held_out_box_lo, config_.held_out_box_hi, config_.held_out_tilt_deg * M_PI / 180,
                        config_.held_out, config_.held_out_seed));
  held_out_before_ = HoldsAt(held_out);
  held_out_after_ = held_out_before_;
  // The moves keep the design's margin too (the plant's errors move the tensions in motion as at a hold), and
  // go by way of the held-out box's centre, level, where a straight one cannot.
  robot::RobotModel narrowed = file;
  narrowed.cable.tension_min_n += config_.tension_margin_n;
  narrowed.cable.tension_max_n -= config_.tension_margin_n;
  const coordinator::SetpointPlanner planner(narrowed, heaviest, coordinator::LengthModel::kOrder3);
  const robot::Pose via = robot::PoseFromCenterOfMass(0.5 * (config_.held_out_box_lo + config_.held_out_box_hi),
                                                      robot::Matrix3::Identity(), body_.center_of_mass_m);
  // First coordinator: the calibration holds, then the held-out ones; its own start hold is the first row's.
  std::vector<coordinator::PoseSample> rows =
      PathThrough(holds_.front().commanded, 1.0, &holds_, config_, scenario->limits, planner, via);
  std::vector<coordinator::PoseSample> before =
      PathThrough(holds_.back().commanded, 0.0, &held_out_before_, config_, scenario->limits, planner, via);
  const double offset_s = rows.back().time_s - before.front().time_s;
  for (CalibrationHold& h : held_out_before_) {
    h.average_from_s += offset_s;
    h.average_to_s += offset_s;
  }
  for (std::size_t k = 1; k < before.size(); ++k) {
    before[k].time_s += offset_s;
    before[k].line = static_cast<int>(rows.size()) + 1;
    rows.push_back(before[k]);
  }
  scenario->poses = rows;
  scenario->trajectory_csv = "(the self-calibration's poses)";
  scenario->start_hold_s = 0;
  // Second coordinator: from where the first stops, after a start hold in which the winches come back.
  second_rows_ = PathThrough(held_out.back(), 1.0, &held_out_after_, config_, scenario->limits, planner, via);
  // The plant's gauges (a truth like plant_errors): each its own offsets, on the scenario's noise.
  Random random(StreamSeed(config_.offset_seed, 0, 77));
  if (config_.tension_offset_max_n > 0 || config_.slope_offset_max_rad > 0 || config_.tension_gain_max > 0) {
    scenario->per_winch_sensors = true;
    for (int i = 0; i < m_; ++i) {
      WinchSensorTruth& w = scenario->winch_sensors[static_cast<std::size_t>(i)];
      w.tension = scenario->sensors.tension;
      w.slope = scenario->sensors.slope;
      w.tension.offset = config_.tension_offset_max_n * (2 * random.Uniform() - 1);
      w.slope.offset = config_.slope_offset_max_rad * (2 * random.Uniform() - 1);
    }
    // After every offset, so that a seed's offsets do not depend on whether the gains are drawn.
    for (int i = 0; i < m_; ++i) {
      scenario->winch_sensors[static_cast<std::size_t>(i)].tension.gain_error =
          config_.tension_gain_max * (2 * random.Uniform() - 1);
    }
  }
  scenario_ = *scenario;
  const double total_s = rows.back().time_s + second_phase_s();
  if (total_s > scenario->max_duration_s) {
    *error = "self_calibration: the run would last " + std::to_string(total_s) + " s of simulated time (" +
             std::to_string(holds_.size()) + " holds of " + std::to_string(config_.hold_s) +
             " s and the moves between them, the held-out poses twice), more than max_duration_s = " +
             std::to_string(scenario->max_duration_s) + " s; raise max_duration_s (or --max-duration) if that is meant";
    return false;
  }
  return true;
}

void SelfCalibrationRun::SetTruth(const robot::RobotModel& plant_robot, const Scenario& scenario,
                                  const double* length_at_zero_m) {
  truth_.robot = plant_robot;
  truth_.body = body_;
  if (scenario.carried_mass_kg > 0) truth_.body.mass_kg = scenario.carried_mass_kg;  // say a tolerance sample's
  cal::CalibrationParameters exits;
  exits.cable_count = m_;
  for (int i = 0; i < m_; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    truth_.encoder_zero_m[k] = scenario.plant_errors.cable[k].encoder_zero_error_m +
                               (scenario.per_winch_sensors ? scenario.winch_sensors[k].encoder_zero_error_m : 0.0);
    if (scenario.per_winch_sensors) {
      truth_.sensor_bias[k].tension_offset_n = scenario.winch_sensors[k].tension.offset;
      truth_.sensor_bias[k].slope_offset_rad = scenario.winch_sensors[k].slope.offset;
      truth_.sensor_bias[k].tension_gain_error = scenario.winch_sensors[k].tension.gain_error;
    }
    length_at_zero_m_[k] = length_at_zero_m[i];
    exits.cable[k].exit_point_m = plant_robot.exit_point(i);
  }
  to_frame_ = cal::CatenaryGaugeTransform(file_, cal::MakeGaugeFrame(file_), exits);
  framed_ = cal::TruthInFrame(truth_, to_frame_);
}

double SelfCalibrationRun::second_phase_s() const {
  // The writes take a few exchanges; 5 s leave room for the resends (coordinator/parameter_writer.h).
  return 5.0 + (second_rows_.empty() ? 0.0 : second_rows_.back().time_s - second_rows_.front().time_s);
}

void SelfCalibrationRun::Collect(std::int64_t t_ns, const coordinator::CoordinatorNode& node, const Plant& plant,
                                 std::vector<CalibrationHold>* holds, std::size_t* cursor) {
  if (!node.streaming()) return;
  const double t = node.trajectory_time_s(t_ns);
  while (*cursor < holds->size() && t > (*holds)[*cursor].average_to_s) ++*cursor;
  if (*cursor == holds->size() || t < (*holds)[*cursor].average_from_s) return;
  CalibrationHold& h = (*holds)[*cursor];
  h.center_of_mass_sum_m += plant.center_of_mass_m();
  ++h.plant_samples;
  bool fresh = true;
  for (int i = 0; i < m_; ++i) {
    const coordinator::WinchView& v = node.winch(i + 1);
    fresh =
        fresh && v.feedback_count != seen_[static_cast<std::size_t>(i)] && v.feedback.state == WinchState::kOperational;
  }
  if (!fresh) return;
  for (int i = 0; i < m_; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const protocol::WinchFeedback& f = node.winch(i + 1).feedback;
    seen_[k] = node.winch(i + 1).feedback_count;
    h.length_sum_m[k] += static_cast<double>(f.unstrained_length_m);
    h.tension_sum_n[k] += static_cast<double>(f.tension_n);
    h.slope_sum_rad[k] += static_cast<double>(f.slope_rad);
  }
  ++h.feedback_samples;
}

// The static error at each verification hold: the plant's mean centre of mass over the hold, in the
// calibration's frame, from where it was sent.
std::vector<double> SelfCalibrationRun::StaticErrors(const std::vector<CalibrationHold>& holds) const {
  std::vector<double> e;
  for (const CalibrationHold& h : holds) {
    if (h.plant_samples == 0) continue;
    const robot::Vector3 reached = to_frame_.Apply(h.center_of_mass_sum_m / h.plant_samples);
    const robot::Vector3 sent = h.commanded.position_m + h.commanded.rotation * body_.center_of_mass_m;
    e.push_back((reached - sent).norm());
  }
  return e;
}

void SelfCalibrationRun::Refuse(const std::string& why) {
  refusal_ = why;
  phase_ = Phase::kRefused;
}

void SelfCalibrationRun::Solve() {
  std::vector<cal::PoseSamples> samples;
  samples_per_hold_min_ = 0;
  for (std::size_t k = 0; k < holds_.size(); ++k) {
    const CalibrationHold& h = holds_[k];
    if (h.feedback_samples == 0) {
      skipped_holds_.push_back("hold " + std::to_string(k + 1) + ": no feedback from every winch in its window");
      continue;
    }
    cal::PoseSamples s;
    s.commanded = h.commanded;
    s.cable_count = m_;
    for (int i = 0; i < m_; ++i) {
      const std::size_t c = static_cast<std::size_t>(i);
      s.cable[c] = {h.length_sum_m[c] / h.feedback_samples, h.tension_sum_n[c] / h.feedback_samples,
                    h.slope_sum_rad[c] / h.feedback_samples};
    }
    samples.push_back(s);
    samples_per_hold_min_ =
        samples_per_hold_min_ == 0 ? h.feedback_samples : std::min(samples_per_hold_min_, h.feedback_samples);
  }
  noise_ = HoldNoise(scenario_, file_, samples_per_hold_min_);
  catenary_ = cal::Calibrate(file_, samples, noise_, SolverOptions(config_, body_));
  cal::CalibrationOptions straight = SolverOptions(config_, body_);
  straight.model = cal::CableModel::kStraight;
  straight.solve_sensor_offsets = false;
  straight.solve_gauge_gains = false;
  straight.max_outliers = 0;  // its misfit is the model's, not the data's
  straight_ = cal::Calibrate(file_, samples, noise_, straight);
  before_m_ = StaticErrors(held_out_before_);
  std::vector<robot::Pose> poses;
  for (const CalibrationHold& h : held_out_before_) poses.push_back(h.commanded);
  std::string why;
  if (straight_.status == cal::Status::kOk) {
    straight_errors_ = cal::CompareWithTruth(straight_.parameters, framed_);
    if (!cal::StaticPositionErrors(cal::CoordinatorModelOf(file_, straight_.parameters), framed_, poses,
                                   &straight_after_m_, &why)) {
      straight_after_m_.clear();
    }
  }
  if (catenary_.status != cal::Status::kOk) {
    Refuse(std::string(cal::Name(catenary_.status)) + ": " + catenary_.message);
    return;
  }
  errors_ = cal::CompareWithTruth(catenary_.parameters, framed_);
  if (!cal::StaticPositionErrors(cal::CoordinatorModelOf(file_, catenary_.parameters), framed_, poses,
                                 &after_statics_m_, &why)) {
    after_statics_m_.clear();
  }
  if (!out_dir_.empty()) {
    const std::string path = out_dir_ + "/calibrated_robot.json";
    if (cal::WriteCalibratedRobotFile(robot_path_, path, catenary_.parameters, &why, &catenary_.identifiability)) {
      robot_file_written_ = path;
    } else {
      Refuse("corrected robot file: " + why);
    }
  }
}

// Every winch's pending write answered (or given up): each one not taken is named.
void SelfCalibrationRun::RequestWrites(coordinator::CoordinatorNode& node, int key_index) {
  const protocol::ParameterKey key = writes_[static_cast<std::size_t>(key_index)];
  const robot::RobotModel calibrated = cal::CalibratedRobot(file_, catenary_.parameters);
  for (int i = 0; i < m_; ++i) {
    const cal::CableCalibration& c = catenary_.parameters.cable[static_cast<std::size_t>(i)];
    double value = 0;
    switch (key) {
      // The encoder's zero: the winch reads length_at_zero + counts, which is e_i more than there is.
      case protocol::ParameterKey::kLengthAtZeroCountM:
        value = length_at_zero_m_[static_cast<std::size_t>(i)] - c.encoder_zero_m;
        break;
      case protocol::ParameterKey::kCableAxialStiffnessN: value = calibrated.AxialStiffnessN(i); break;
      case protocol::ParameterKey::kTensionOffsetN: value = c.tension_offset_n; break;
      case protocol::ParameterKey::kSlopeOffsetRad: value = c.slope_offset_rad; break;
      case protocol::ParameterKey::kTensionGainError: value = c.tension_gain_error; break;
      default: break;
    }
    node.RequestParameterWrite(i + 1, key, static_cast<float>(value));
  }
}

bool SelfCalibrationRun::AllAnswered(const coordinator::CoordinatorNode& node, int key_index, const char* what) {
  for (int i = 0; i < m_; ++i) {
    if (node.parameter_write(i + 1).pending) return false;
  }
  for (int i = 0; i < m_; ++i) {
    const coordinator::ParameterWrite& w = node.parameter_write(i + 1);
    asked_[static_cast<std::size_t>(i)][static_cast<std::size_t>(key_index)] = static_cast<double>(w.value);
    in_force_[static_cast<std::size_t>(i)][static_cast<std::size_t>(key_index)] =
        w.answered ? static_cast<double>(w.value_in_force) : NAN;
    if (w.answered && w.status == protocol::ParameterStatus::kOk) {
      ++writes_ok_;
    } else {
      write_refusals_.push_back("winch " + std::to_string(i + 1) + " " + what + ": " +
                                (w.answered ? std::string(protocol::Name(w.status)) : std::string("no answer")));
    }
  }
  return true;
}

bool SelfCalibrationRun::StartSecondCoordinator(hal::Can& can, std::string* error) {
  const robot::RobotModel calibrated = cal::CalibratedRobot(file_, catenary_.parameters);
  if (!second_trajectory_.BuildFromPoses(second_rows_, body_.center_of_mass_m, 0.0, 0.5, error)) return false;
  // With the platform's statics the fit found the carried mass too: the verification plans with it.
  const double mass_kg = scenario_.mass_kg * (config_.solve_gauge_gains ? catenary_.carried_mass_factor : 1.0);
  second_stream_ = std::make_unique<coordinator::SetpointStream>(
      calibrated, second_trajectory_, coordinator::MassSchedule{mass_kg, {}, 0, 1}, StreamConfigOf(scenario_, shared_));
  coordinator::CoordinatorConfig cc = CoordinatorConfigOf(scenario_, m_, shared_);
  cc.settle_at_end = false;  // its path ends 0.5 s after its last pose: the drums brake where they are
  second_ = std::make_unique<coordinator::CoordinatorNode>(cc, can, second_stream_->AsSource(),
                                                           second_trajectory_.duration_s());
  second_stream_->AttachFeedback(second_.get());
  return true;
}

bool SelfCalibrationRun::Step(std::int64_t t_ns, coordinator::CoordinatorNode& first, hal::Can& can, const Plant& plant,
                              std::string* error) {
  if (second_) {
    second_->Step(t_ns);
  } else {
    first.Step(t_ns);
  }
  auto next = [&](Phase p) {
    phase_ = p;
    phase_since_ns_ = t_ns;
  };
  switch (phase_) {
    case Phase::kCollecting:
      Collect(t_ns, first, plant, &holds_, &hold_cursor_);
      Collect(t_ns, first, plant, &held_out_before_, &before_cursor_);
      if (first.done()) {
        Solve();
        if (phase_ != Phase::kRefused) next(Phase::kAwaitHold);
      }
      break;
    case Phase::kAwaitHold:
      if (first.all_holding()) {
        next(Phase::kPreOperational);
      } else if (t_ns - phase_since_ns_ > Ns(3.0)) {
        Refuse("the winches did not all hold within 3 s of the end of the calibration's trajectory");
      }
      break;
    case Phase::kPreOperational: {
      const std::int64_t in_phase_ns = t_ns - phase_since_ns_;
      bool all = true;
      for (int i = 0; i < m_; ++i) all = all && first.winch(i + 1).state == WinchState::kPreOperational;
      if (all) {
        write_count_ = 0;
        writes_[static_cast<std::size_t>(write_count_++)] = protocol::ParameterKey::kLengthAtZeroCountM;
        writes_[static_cast<std::size_t>(write_count_++)] = protocol::ParameterKey::kCableAxialStiffnessN;
        if (config_.solve_sensor_offsets) {
          writes_[static_cast<std::size_t>(write_count_++)] = protocol::ParameterKey::kTensionOffsetN;
          writes_[static_cast<std::size_t>(write_count_++)] = protocol::ParameterKey::kSlopeOffsetRad;
        }
        if (config_.solve_gauge_gains) {
          writes_[static_cast<std::size_t>(write_count_++)] = protocol::ParameterKey::kTensionGainError;
        }
        write_index_ = 0;
        RequestWrites(first, write_index_);
        next(Phase::kWriting);
      } else if (in_phase_ns > Ns(3.0)) {
        Refuse("the winches did not all go pre-operational within 3 s");
      } else if (in_phase_ns >= commands_sent_ * Ns(0.5)) {
        // Pre-operational takes every parameter (winch_controller.cc); asked again while not every winch is.
        protocol::StateCommand c;
        c.command = protocol::StateCommandCode::kEnterPreOperational;
        c.target_node = 0;
        c.sequence = static_cast<std::uint8_t>(commands_sent_++);
        hal::CanFrame frame;
        if (protocol::Encode(c, frame) == hal::Status::kOk) (void)can.Send(frame);
      }
      break;
    }
    case Phase::kWriting:
      if (!AllAnswered(first, write_index_, protocol::Name(writes_[static_cast<std::size_t>(write_index_)]))) break;
      if (++write_index_ < write_count_) {
        RequestWrites(first, write_index_);
        break;
      }
      if (!write_refusals_.empty()) {
        Refuse("parameter writes refused: " + write_refusals_.front());
        break;
      }
      if (!StartSecondCoordinator(can, error)) return false;
      next(Phase::kVerifying);
      break;
    case Phase::kVerifying:
      Collect(t_ns, *second_, plant, &held_out_after_, &after_cursor_);
      if (second_->done()) {
        after_m_ = StaticErrors(held_out_after_);
        next(Phase::kDone);
      } else if (second_->phase() == coordinator::CoordinatorPhase::kFaulted) {
        Refuse("the verification's coordinator stopped on a fault");
      }
      break;
    case Phase::kDone:
    case Phase::kRefused: break;
  }
  (void)error;
  return true;
}

}  // namespace cdpr::sim
