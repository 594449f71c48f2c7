#include "sim/run_setup.h"

#include <cmath>
#include <cstdint>
#include <vector>

#include "coordinator/trajectory_check.h"
#include "sim/plant_errors.h"

namespace cdpr::sim {
namespace {

std::int64_t Ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

}  // namespace

bool BuildMotion(const Scenario& s, const robot::RobotModel& robot, Motion* out, std::string* error) {
  if (s.self_calibration.enabled && s.poses.empty()) {
    *error = "scenario '" + s.name + "': 'self_calibration' runs in cdpr_sim, which chooses its poses when the run " +
             "is set up; this program has no path for it";
    return false;
  }
  out->end_hold_s = s.end_hold_s;
  out->masses = {s.mass_kg, s.mass_sweep_kg, s.start_hold_s, s.sweep_step_s};
  if (!s.mass_sweep_kg.empty()) out->end_hold_s += s.sweep_step_s * static_cast<double>(s.mass_sweep_kg.size());
  return s.poses.empty()
             ? out->trajectory.Build(s.waypoints_com_m, s.limits, s.dwell_s, s.start_hold_s, out->end_hold_s, error)
             : out->trajectory.BuildFromPoses(s.poses, robot.platform.center_of_mass_m, s.start_hold_s, out->end_hold_s,
                                              error);
}

coordinator::SetpointStreamConfig StreamConfigOf(const Scenario& s, const winch::WinchConfig& shared) {
  coordinator::SetpointStreamConfig stream;
  stream.model = s.model;
  stream.plan_inertial_force = s.platform == PlatformModel::kDynamic && s.plan_inertial_force;
  // Measured-tension feedback leaves the internal forces to the coordinator (setpoint_planner.h); the winch
  // applies only feedback_blend of the measured tension error, so only that share drifts.
  stream.regulate_internal_forces = s.feedback != winch::FeedbackUse::kPlannedTension;
  stream.internal_force_gain =
      s.internal_force_gain *
      (s.feedback == winch::FeedbackUse::kBlend ? static_cast<double>(shared.feedback_blend) : 1.0);
  return stream;
}

bool CheckMotion(const Scenario& s, const Motion& motion, const winch::WinchConfig& shared,
                 const coordinator::SetpointStreamConfig& stream_config, coordinator::SetpointStream& stream,
                 coordinator::PosePlan* plan0, std::string* error) {
  const coordinator::Trajectory& trajectory = motion.trajectory;
  const coordinator::WinchLimits winch{shared.velocity_limit_m_per_s, shared.acceleration_limit_m_per_s2};
  const std::vector<coordinator::TrajectoryProblem> problems = coordinator::CheckTrajectory(
      trajectory, stream.PlannerAt(0), s.limits, 0.01, stream_config.plan_inertial_force, winch);
  if (!problems.empty()) {
    *error = (trajectory.has_orientation() ? "trajectory_csv '" + s.trajectory_csv + "': "
                                           : std::string("waypoints_com_m: ")) +
             coordinator::DescribeProblems(problems, 8);
    return false;
  }
  const coordinator::TrajectorySample start = trajectory.Sample(0);
  if (!stream.PlannerAt(0).Plan(start.position_m, start.rotation, plan0, error)) {
    *error = "initial pose: " + *error;
    return false;
  }
  return true;
}

coordinator::CoordinatorConfig CoordinatorConfigOf(const Scenario& s, int winch_count,
                                                   const winch::WinchConfig& shared) {
  coordinator::CoordinatorConfig cc;
  const double time_constant_s = 1.0 / (2.0 * M_PI * static_cast<double>(shared.feedback_bandwidth_hz));
  cc.settle_at_end =
      s.feedback != winch::FeedbackUse::kPlannedTension && s.end_hold_s >= kSettleRestTimeConstants * time_constant_s;
  cc.winch_count = winch_count;
  cc.exchange_period_ns = Ns(1.0 / s.exchange_rate_hz);
  cc.setpoint_lead_ns = 2 * cc.exchange_period_ns;
  // The noise check guards the loop that uses the gauges; with planned feedback nothing does (and an undamped
  // plant's ringing cable modes, the camera robot's 18 Hz, would read as noise).
  if (s.feedback == winch::FeedbackUse::kPlannedTension) cc.gauge_noise.noise_limit_n = 0;
  // With planned feedback no loop uses the gauges: the cross-check names none, but a lost gauge's winch goes on
  // as with measured feedback, its cable watched from the statics.
  cc.fall_back_on_named_gauge = s.gauge_fallback;
  cc.cross_check_names_gauges = s.feedback != winch::FeedbackUse::kPlannedTension;
  // A lost gauge's cable is held to its winch's own tension range, from the statics.
  cc.lost_gauge_tension_min_n = static_cast<double>(shared.tension_min_n);
  cc.lost_gauge_tension_max_n = static_cast<double>(shared.tension_max_n);
  return cc;
}

coordinator::GaugeResidualConfig GaugeResidualConfigOf(const Scenario& s, const ToleranceEnvelope* envelope,
                                                       const robot::RobotModel& model) {
  coordinator::GaugeResidualConfig c;
  c.exchange_period_s = 1.0 / s.exchange_rate_hz;
  if (envelope != nullptr) {
    const auto widest = [](const ToleranceRange& r) { return std::fmax(std::fabs(r.min), std::fabs(r.max)); };
    c.tolerated_offset_n = widest(envelope->tension_offset_n);
    c.tolerated_gain = widest(envelope->tension_gain_error);
    c.tolerated_slope_offset_rad = widest(envelope->slope_offset_rad);
  }
  const auto calibrated = [&](const Eigen::Array<double, robot::kMaxCables, 1>& sigma, double* tolerated) {
    const auto stated = sigma.head(model.cable_count);
    if (model.cable_count > 0 && (stated >= 0).all()) {
      *tolerated = std::fmin(*tolerated, kCalibratedGaugeSigmas * stated.maxCoeff());
    }
  };
  calibrated(model.tension_offset_sigma_n, &c.tolerated_offset_n);
  calibrated(model.tension_gain_sigma, &c.tolerated_gain);
  calibrated(model.slope_offset_sigma_rad, &c.tolerated_slope_offset_rad);
  return c;
}

winch::WinchConfig MakeWinchConfig(const robot::RobotModel& robot, int i, const Scenario& s,
                                   double length_at_zero_count_m) {
  winch::WinchConfig c;
  c.node_id = static_cast<std::uint8_t>(i + 1);
  c.control_rate_hz = static_cast<float>(s.control_rate_hz);
  c.exchange_rate_hz = static_cast<float>(s.exchange_rate_hz);
  c.exit_point_x_m = static_cast<float>(robot.exit_point(i).x());
  c.exit_point_y_m = static_cast<float>(robot.exit_point(i).y());
  c.exit_point_z_m = static_cast<float>(robot.exit_point(i).z());
  c.drum_radius_m = static_cast<float>(robot.winch.drum_radius_m);
  c.encoder_counts_per_turn = static_cast<float>(s.sensors.encoder_counts_per_turn);
  // The drum reads encoder_zero_m more than the cable has (a calibrated model's), so its length at zero count is
  // that much less: what a self-calibration writes to the winch.
  c.length_at_zero_count_m = static_cast<float>(length_at_zero_count_m - robot.encoder_zero_m(i));
  c.tension_offset_n = static_cast<float>(robot.tension_offset_n(i));
  c.tension_gain_error = static_cast<float>(robot.tension_gain_error(i));
  c.slope_offset_rad = static_cast<float>(robot.slope_offset_rad(i));
  c.weight_per_length_n_per_m = static_cast<float>(robot.cable.weight_per_length_n_per_m);
  c.axial_stiffness_n = static_cast<float>(robot.AxialStiffnessN(i));
  c.tension_min_n = static_cast<float>(robot.cable.tension_min_n);
  c.tension_max_n = static_cast<float>(robot.cable.tension_max_n);
  switch (s.model) {
    case coordinator::LengthModel::kOrder1: c.model_order = cable::SeriesOrder::kMassOnly; break;
    case coordinator::LengthModel::kOrder2: c.model_order = cable::SeriesOrder::kMassAndElastic; break;
    default: c.model_order = cable::SeriesOrder::kThirdOrder; break;
  }
  c.feedback_use = s.feedback;
  // The coordinator that falls back on a named gauge also watches a lost one's cable (CoordinatorConfig).
  c.gauge_loss_fallback = s.gauge_fallback ? 1.0f : 0.0f;
  return c;
}

bool PlantRobotOf(const Scenario& s, const robot::RobotModel& robot, robot::RobotModel* plant_robot,
                  std::string* error) {
  *plant_robot = robot;
  for (int i = 0; i < robot.cable_count; ++i) {
    plant_robot->axial_stiffness_factor(i) = s.plant_axial_stiffness_factor[static_cast<std::size_t>(i)];
  }
  return ApplyPlantErrors(s.plant_errors, plant_robot, error);
}

PlantConfig PlantConfigOf(const Scenario& s, const robot::RobotModel& robot, const robot::RobotModel& plant_robot,
                          double mass_kg) {
  PlantConfig config;
  config.robot = plant_robot;
  config.body = robot.platform;
  config.body.mass_kg = mass_kg;
  config.platform = s.platform;
  config.linear_damping_n_s_per_m = s.linear_damping_n_s_per_m;
  config.angular_damping_n_m_s = s.angular_damping_n_m_s;
  config.cables = s.plant_cables;
  config.damping = s.PlatformDampingUsed();
  config.sensors = s.sensors;
  config.per_winch_sensors = s.per_winch_sensors;
  config.winch_sensors = s.winch_sensors;
  ApplyEncoderZeroErrors(s.plant_errors, plant_robot.cable_count,
                         WinchSensorTruth{s.sensors.tension, s.sensors.slope, 0}, &config.per_winch_sensors,
                         config.winch_sensors.data());
  config.seed = s.seed;
  config.drum.inertia_kg_m2 = robot.winch.inertia_at_drum_axis_kg_m2;
  config.drum.radius_m = robot.winch.drum_radius_m;
  return config;
}

std::vector<GaugeFallbackRecord> GaugeFallbackRecordsOf(const coordinator::CoordinatorNode& node) {
  std::vector<GaugeFallbackRecord> records;
  for (const coordinator::GaugeFallback& f : node.gauge_fallbacks()) {
    GaugeFallbackRecord r;
    r.time_s = static_cast<double>(f.time_ns) * 1e-9;
    r.node = f.node;
    r.code = protocol::Name(f.code);
    r.detail = static_cast<double>(f.detail);
    r.gauge_lost = f.gauge_lost;
    if (f.in_force_ns >= 0) r.in_force_s = static_cast<double>(f.in_force_ns) * 1e-9;
    if (!std::isnan(f.statics_tension_min_n)) {
      r.statics_tension_min_n = static_cast<double>(f.statics_tension_min_n);
      r.statics_tension_max_n = static_cast<double>(f.statics_tension_max_n);
      r.statics_tension_bound_n = static_cast<double>(f.statics_tension_bound_n);
    }
    records.push_back(r);
  }
  return records;
}

}  // namespace cdpr::sim
