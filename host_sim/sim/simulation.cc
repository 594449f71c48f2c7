#include "sim/simulation.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <fstream>
#include <memory>
#include <thread>

#include "coordinator/coordinator_node.h"
#include "coordinator/setpoint_planner.h"
#include "coordinator/stiffness_calibration.h"
#include "coordinator/trajectory.h"
#include "coordinator/trajectory_check.h"
#include "hal/host/bus.h"
#include "hal/testing/manual_clock.h"
#include "protocol/frames.h"
#include "robot/robot_model.h"
#include "sim/can_log.h"
#include "sim/fault_bus.h"
#include "sim/feedback_margin.h"
#include "sim/lockstep_can.h"
#include "sim/plant.h"
#include "sim/scenario_robot.h"
#include "sim/winch_pool.h"
#include "winch/feedback_correction.h"

namespace cdpr::sim {
namespace {

using Clock = std::chrono::steady_clock;
using robot::Vector3;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
std::int64_t Ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

const char* FeedbackName(winch::FeedbackUse f) {
  switch (f) {
    case winch::FeedbackUse::kPlannedTension: return "planned";
    case winch::FeedbackUse::kMeasuredTension: return "measured";
    case winch::FeedbackUse::kBlend: return "blend";
  }
  return "unknown";
}

// The coordinator's knowledge of the load: the scenario's mass, or the sweep's step at time t.
struct MassSchedule {
  double base_kg = 0;
  std::vector<double> sweep_kg;
  double start_s = 0, step_s = 1;
  double At(double t_s) const {
    if (sweep_kg.empty()) return base_kg;
    const double k = std::floor((t_s - start_s) / step_s);
    const int i = static_cast<int>(std::fmax(0.0, std::fmin(k, static_cast<double>(sweep_kg.size() - 1))));
    return sweep_kg[static_cast<std::size_t>(i)];
  }
};

winch::WinchConfig MakeWinchConfig(const robot::RobotModel& robot, int i, const Scenario& s, const Plant& plant) {
  winch::WinchConfig c;
  c.node_id = static_cast<float>(i + 1);
  c.control_rate_hz = static_cast<float>(s.control_rate_hz);
  c.exchange_rate_hz = static_cast<float>(s.exchange_rate_hz);
  c.exit_point_x_m = static_cast<float>(robot.exit_point(i).x());
  c.exit_point_y_m = static_cast<float>(robot.exit_point(i).y());
  c.exit_point_z_m = static_cast<float>(robot.exit_point(i).z());
  c.drum_radius_m = static_cast<float>(plant.config().drum.radius_m);
  c.encoder_counts_per_turn = static_cast<float>(plant.config().sensors.encoder_counts_per_turn);
  c.length_at_zero_count_m = static_cast<float>(plant.length_at_zero_m(i));
  c.weight_per_length_n_per_m = static_cast<float>(robot.cable.weight_per_length_n_per_m);
  c.axial_stiffness_n = static_cast<float>(robot.cable.axial_stiffness_n);
  c.tension_min_n = static_cast<float>(robot.cable.tension_min_n);
  c.tension_max_n = static_cast<float>(robot.cable.tension_max_n);
  switch (s.model) {
    case coordinator::LengthModel::kOrder1: c.model_order = 1; break;
    case coordinator::LengthModel::kOrder2: c.model_order = 2; break;
    default: c.model_order = 3; break;
  }
  c.feedback_use = static_cast<float>(static_cast<int>(s.feedback));
  return c;
}

// Measured-tension feedback puts the tension sensor's noise into every length target, scaled by the
// model's dL0/dtbx. Above kMaxLengthNoiseM per sample the winch's length reference (which follows the
// target's differences as a velocity) spends its time at the acceleration limit and lags behind.
constexpr double kMaxLengthNoiseM = 0.5e-3;

std::string NoiseAmplificationWarning(const robot::RobotModel& robot, const coordinator::PosePlan& plan,
                                      const Scenario& s, const winch::WinchConfig& config) {
  // The estimator passes white noise with the gain d + (1 - d) sqrt(alpha / (2 - alpha)) (feedback_correction.h;
  // its low-pass is stepped once per exchange period).
  const double alpha = winch::EstimatorGain(config.feedback_bandwidth_hz, static_cast<float>(1.0 / s.exchange_rate_hz));
  const double d = config.feedback_direct_share;
  const double share = (s.feedback == winch::FeedbackUse::kBlend ? static_cast<double>(config.feedback_blend) : 1.0) *
                       (d + (1 - d) * std::sqrt(alpha / (2 - alpha)));
  double worst_m = 0, worst_slope = 0;
  int worst = -1;
  for (int i = 0; i < plan.cable_count; ++i) {
    double slope = 0;
    if (!coordinator::UnstrainedLengthPerForce(robot, plan.cable[static_cast<std::size_t>(i)], s.model, &slope)) continue;
    const double noise_m = std::fabs(slope) * s.sensors.tension.noise_stddev * share;
    if (noise_m > worst_m) {
      worst_m = noise_m;
      worst_slope = slope;
      worst = i;
    }
  }
  if (worst < 0 || worst_m <= kMaxLengthNoiseM) return "";
  char text[512];
  std::snprintf(text, sizeof text,
                "feedback %s: cable %d's dL0/dtbx is %.3f mm/N at the start, so the %.2f N tension-sensor noise "
                "becomes %.2f mm of length-target noise per sample (more than %.1f mm); the winches' length "
                "references may saturate and lag into a tracking_error fault. Use --feedback planned, a smaller "
                "feedback_direct_share or feedback_blend, or less sensor noise (docs/feedback_design.md)",
                s.feedback == winch::FeedbackUse::kBlend ? "blend" : "measured", worst + 1, worst_slope * 1e3,
                s.sensors.tension.noise_stddev, worst_m * 1e3, kMaxLengthNoiseM * 1e3);
  return text;
}

class CsvLog {
 public:
  bool Open(const std::string& path, int cables) {
    f_ = std::fopen(path.c_str(), "w");
    if (f_ == nullptr) return false;
    std::fprintf(f_, "time_s,target_x_m,target_y_m,target_z_m,reached_x_m,reached_y_m,reached_z_m,error_mm,bus_load_percent");
    for (int i = 1; i <= cables; ++i) {
      std::fprintf(f_, ",l0_command_%d_m,drum_length_%d_m,tension_%d_n,slope_%d_rad,state_%d", i, i, i, i, i);
    }
    std::fprintf(f_, "\n");
    return true;
  }
  ~CsvLog() {
    if (f_ != nullptr) std::fclose(f_);
  }
  std::FILE* file() { return f_; }

 private:
  std::FILE* f_ = nullptr;
};

}  // namespace

int RunSimulation(const Scenario& scenario, const RunOptions& options, Summary* summary) {
  Summary& sum = *summary;
  sum = Summary{};
  sum.scenario = scenario.name;
  sum.model = coordinator::LengthModelName(scenario.model);
  sum.feedback = FeedbackName(scenario.feedback);
  sum.bus = options.bus_uri;
  sum.mode = options.winch_processes ? "processes" : "in-process";
  sum.platform = scenario.platform == PlatformModel::kQuasiStatic ? "quasi-static" : "dynamic";
  sum.mass_kg = scenario.mass_kg;
  const auto fail = [&](const std::string& message) {
    sum.error = message;
    return 2;
  };

  robot::RobotModel robot;
  std::string error;
  if (!LoadScenarioRobot(scenario, &robot, &error)) return fail(error);
  const int m = robot.cable_count;
  // The plant is the truth; `robot` is what the coordinator and the winches believe (a wrong EA0 if said).
  const robot::RobotModel plant_robot = robot;
  robot.cable.axial_stiffness_n *= scenario.model_axial_stiffness_factor;
  const double unplanned_mass_kg = scenario.carried_mass_kg > 0 ? scenario.carried_mass_kg - scenario.mass_kg : 0.0;

  // Motion and load.
  coordinator::Trajectory trajectory;
  double end_hold_s = scenario.end_hold_s;
  MassSchedule masses{scenario.mass_kg, scenario.mass_sweep_kg, scenario.start_hold_s, scenario.sweep_step_s};
  if (!scenario.mass_sweep_kg.empty()) {
    end_hold_s += scenario.sweep_step_s * static_cast<double>(scenario.mass_sweep_kg.size());
  }
  const bool built = scenario.poses.empty()
                         ? trajectory.Build(scenario.waypoints_com_m, scenario.limits, scenario.dwell_s,
                                            scenario.start_hold_s, end_hold_s, &error)
                         : trajectory.BuildFromPoses(scenario.poses, robot.platform.center_of_mass_m,
                                                     scenario.start_hold_s, end_hold_s, &error);
  if (!built) return fail(error);
  using PlannerCache = std::map<double, std::unique_ptr<coordinator::SetpointPlanner>>;
  PlannerCache planners, corrected_planners;
  auto planner_in = [&](PlannerCache& cache, const robot::RobotModel& model,
                        double t_s) -> const coordinator::SetpointPlanner& {
    const double mass = masses.At(t_s);
    auto& p = cache[mass];
    if (!p) {
      robot::MassProperties body = model.platform;
      body.mass_kg = mass;
      p = std::make_unique<coordinator::SetpointPlanner>(model, body, scenario.model);
    }
    return *p;
  };
  auto planner_at = [&](double t_s) -> const coordinator::SetpointPlanner& { return planner_in(planners, robot, t_s); };

  // A user's trajectory is checked whole before anything moves (every 10 ms and every row).
  if (trajectory.has_orientation()) {
    const std::vector<coordinator::TrajectoryProblem> problems = coordinator::CheckTrajectory(
        trajectory, planner_at(0), scenario.limits, 0.01,
        scenario.platform == PlatformModel::kDynamic && scenario.plan_inertial_force);
    if (!problems.empty()) {
      return fail("trajectory_csv '" + scenario.trajectory_csv + "': " + coordinator::DescribeProblems(problems, 8));
    }
  }

  // The plant starts at rest where the first plan puts it.
  coordinator::PosePlan plan0;
  if (!planner_at(0).Plan(trajectory.Sample(0).position_m, trajectory.Sample(0).rotation, &plan0, &error)) {
    return fail("initial pose: " + error);
  }
  PlantConfig plant_config;
  plant_config.robot = plant_robot;
  plant_config.body = robot.platform;
  plant_config.body.mass_kg = masses.At(0) + unplanned_mass_kg;
  plant_config.platform = scenario.platform;
  plant_config.linear_damping_n_s_per_m = scenario.linear_damping_n_s_per_m;
  plant_config.angular_damping_n_m_s = scenario.angular_damping_n_m_s;
  plant_config.sensors = scenario.sensors;
  plant_config.seed = scenario.seed;
  plant_config.drum.inertia_kg_m2 = robot.winch.inertia_at_drum_axis_kg_m2;
  plant_config.drum.radius_m = robot.winch.drum_radius_m;
  double lengths0[8];
  for (int i = 0; i < m; ++i) lengths0[i] = plan0.cable[static_cast<std::size_t>(i)].unstrained_length_m;
  Plant plant;
  if (!plant.Init(plant_config, plan0.pose, lengths0, &error)) return fail(error);
  for (const SensorFault& f : scenario.faults.sensors) {
    if (f.node < 1 || f.node > m) return fail("sensor fault on node " + std::to_string(f.node) + ": no such winch");
    (f.channel == SensorFault::Channel::kTension ? plant.tension_channel(f.node - 1) : plant.slope_channel(f.node - 1))
        .SetFailure(f.failure);
  }

  // The coordinator's bus endpoint: lockstep delivery of the winches' frames, its own send faults.
  hal::testing::ManualClock coordinator_clock;
  hal::host::BusOptions bus_options;
  bus_options.clock = &coordinator_clock;
  std::unique_ptr<hal::host::HostCan> endpoint = hal::host::OpenBus(options.bus_uri, error, bus_options);
  if (!endpoint) return fail(error);
  LockstepCan coordinator_lockstep(*endpoint, &IsWinchFrame);
  // Above the lockstep layer and below the coordinator's send faults: every frame that is on the bus.
  CanLogTap coordinator_tap(coordinator_lockstep, coordinator_clock);
  if (!options.can_log_path.empty() && !coordinator_tap.Open(options.can_log_path, "can0", &error)) return fail(error);
  const FaultPlan& faults = scenario.faults;
  FaultyCan coordinator_can(coordinator_tap, coordinator_clock,
                            faults.bus_node == 0 ? faults.bus : BusFaultSpec{}, StreamSeed(scenario.seed, 0, 3));
  coordinator::CoordinatorConfig cc;
  cc.winch_count = m;
  cc.exchange_period_ns = Ns(1.0 / scenario.exchange_rate_hz);
  cc.setpoint_lead_ns = 2 * cc.exchange_period_ns;
  cc.recover_after_fault = faults.kill_node > 0 && faults.restart_after_ns >= 0;
  double plan_nu_max = 0, plan_eta_max = 0;
  // Measured-tension feedback leaves the internal forces to the coordinator (setpoint_planner.h).
  const bool regulate_internal_forces = scenario.feedback != winch::FeedbackUse::kPlannedTension;
  winch::WinchConfig shared_config;
  if (!ApplyWinchParameters(scenario, &shared_config, &error)) return fail(error);
  if (scenario.platform == PlatformModel::kDynamic && scenario.feedback != winch::FeedbackUse::kPlannedTension) {
    // The estimator's margin on this plant (docs/feedback_design.md), at the start pose and mass.
    robot::MassProperties body = robot.platform;
    body.mass_kg = masses.At(0);
    FeedbackMargin margin;
    const std::string refusal = CheckFeedbackMargin(robot, body, plan0, scenario, shared_config, &margin, &error);
    sum.feedback_damping_ratio = margin.least_damping_ratio;
    if (!refusal.empty() && !scenario.allow_unstable_feedback) return fail(refusal);
  }
  if (scenario.feedback != winch::FeedbackUse::kPlannedTension) {
    const std::string w = NoiseAmplificationWarning(robot, plan0, scenario, shared_config);
    if (!w.empty()) {
      sum.warnings.push_back(w);
      if (options.progress) std::fprintf(stderr, "cdpr_sim: warning: %s\n", w.c_str());
    }
  }
  // The winch applies only feedback_blend of the measured tension error, so only that share drifts.
  const double internal_force_gain =
      scenario.internal_force_gain *
      (scenario.feedback == winch::FeedbackUse::kBlend ? static_cast<double>(shared_config.feedback_blend) : 1.0);
  const bool plan_inertia = scenario.platform == PlatformModel::kDynamic && scenario.plan_inertial_force;
  coordinator::CoordinatorNode* coordinator_ptr = nullptr;
  // EA0 calibration at rest (scenario "stiffness_calibration"; planned feedback uses no sensor, so none).
  coordinator::StiffnessCalibrationConfig calibration_config = scenario.stiffness_calibration;
  if (scenario.feedback == winch::FeedbackUse::kPlannedTension) calibration_config.duration_s = 0;
  coordinator::StiffnessCalibration calibration;
  if (!calibration.Init(robot, calibration_config, &error)) return fail(error);
  if (calibration.enabled() && calibration_config.duration_s + calibration_config.ramp_s > scenario.start_hold_s) {
    return fail("stiffness_calibration: duration_s + ramp_s = " + std::to_string(calibration_config.duration_s +
                calibration_config.ramp_s) + " s must fit in start_hold_s = " + std::to_string(scenario.start_hold_s) +
                " s (the platform must be at rest)");
  }
  std::array<std::uint32_t, 8> calibration_seen{};
  std::string plan_error;
  auto source = [&](double t_s, int n, float* length, float* tension) {
    coordinator::PosePlan plan;
    const coordinator::TrajectorySample target = trajectory.Sample(t_s);
    const Vector3 acceleration = plan_inertia ? target.acceleration_m_per_s2 : Vector3::Zero();
    const Vector3 angular_velocity = plan_inertia ? target.angular_velocity_rad_per_s : Vector3::Zero();
    const Vector3 angular_acceleration = plan_inertia ? target.angular_acceleration_rad_per_s2 : Vector3::Zero();
    if (calibration.enabled() && coordinator_ptr != nullptr && coordinator_ptr->streaming()) {
      // A sample when every winch has fed back since the last one, operational.
      double t[8], s[8], l[8];
      bool fresh = true;
      for (int i = 0; i < n; ++i) {
        const coordinator::WinchView& v = coordinator_ptr->winch(i + 1);
        fresh = fresh && v.feedback_count != calibration_seen[static_cast<std::size_t>(i)] &&
                v.feedback.state == protocol::WinchState::kOperational;
        t[i] = static_cast<double>(v.feedback.tension_n);
        s[i] = static_cast<double>(v.feedback.slope_rad);
        l[i] = static_cast<double>(v.feedback.unstrained_length_m);
      }
      if (fresh) {
        for (int i = 0; i < n; ++i) calibration_seen[static_cast<std::size_t>(i)] = coordinator_ptr->winch(i + 1).feedback_count;
      }
      calibration.Step(t_s, fresh ? t : nullptr, s, l, plan0.pose);
    }
    const double corrected_share = calibration.CorrectedShare(t_s);
    const robot::RobotModel& model = corrected_share > 0 ? calibration.corrected_model() : robot;
    if (corrected_share < 1 && !planner_at(t_s).Plan(target.position_m, target.rotation, &plan, &plan_error,
                                                     acceleration, angular_velocity, angular_acceleration)) {
      return false;
    }
    if (corrected_share > 0) {
      coordinator::PosePlan corrected;
      if (!planner_in(corrected_planners, model, t_s).Plan(target.position_m, target.rotation, &corrected, &plan_error,
                                                           acceleration, angular_velocity, angular_acceleration)) {
        return false;
      }
      for (int i = 0; corrected_share < 1 && i < n; ++i) {
        double& l0 = corrected.cable[static_cast<std::size_t>(i)].unstrained_length_m;
        const double old_l0 = plan.cable[static_cast<std::size_t>(i)].unstrained_length_m;
        l0 = old_l0 + corrected_share * (l0 - old_l0);
      }
      plan = corrected;
    }
    double correction[8] = {};
    if (regulate_internal_forces && coordinator_ptr != nullptr &&
        coordinator_ptr->streaming()) {
      double measured[8];
      for (int i = 0; i < n; ++i) {
        const protocol::WinchFeedback& f = coordinator_ptr->winch(i + 1).feedback;
        measured[i] = static_cast<double>(f.tension_n) * std::cos(static_cast<double>(f.slope_rad));
      }
      if (!coordinator::NullSpaceLengthCorrection(model, plan, scenario.model, measured, internal_force_gain,
                                                  correction)) {
        for (double& c : correction) c = 0;
      }
    }
    for (int i = 0; i < n; ++i) {
      length[i] = static_cast<float>(plan.cable[static_cast<std::size_t>(i)].unstrained_length_m + correction[i]);
      tension[i] = static_cast<float>(plan.cable[static_cast<std::size_t>(i)].horizontal_force_n);
    }
    plan_nu_max = std::fmax(plan_nu_max, plan.nu_max);
    plan_eta_max = std::fmax(plan_eta_max, plan.eta_max);
    return true;
  };
  coordinator::CoordinatorNode coordinator(cc, coordinator_can, source, trajectory.duration_s());
  coordinator_ptr = &coordinator;

  // The winches.
  std::unique_ptr<WinchPool> pool =
      options.winch_processes ? MakeProcessPool(options.winch_executable) : MakeInProcessPool();
  std::array<WinchStart, 8> starts{};
  std::array<std::uint64_t, 8> coordinator_frames_at_start{};
  std::array<std::uint64_t, 8> winch_frames_base{};
  std::array<WinchReport, 8> reports{};
  std::array<WinchIo, 8> io{};
  for (int i = 0; i < m; ++i) {
    WinchStart& s = starts[static_cast<std::size_t>(i)];
    s.config = MakeWinchConfig(robot, i, scenario, plant);
    if (!ApplyWinchParameters(scenario, &s.config, &error)) return fail(error);
    s.faults = (faults.bus_node == 0 || faults.bus_node == i + 1) ? faults.bus : BusFaultSpec{};
    s.seed = StreamSeed(scenario.seed, static_cast<std::uint64_t>(i) + 1, 3);
    std::snprintf(s.bus_uri, sizeof s.bus_uri, "%s", options.bus_uri.c_str());
    if (!pool->Start(i + 1, s, &error)) return fail(error);
  }

  // Output.
  std::unique_ptr<CsvLog> log;
  if (!options.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(options.out_dir, ec);
    log = std::make_unique<CsvLog>();
    if (!log->Open(options.out_dir + "/log.csv", m)) return fail("cannot write " + options.out_dir + "/log.csv");
  }

  const std::int64_t dt_ns = Ns(1.0 / scenario.control_rate_hz);
  const double dt_s = static_cast<double>(dt_ns) * 1e-9;
  const std::int64_t log_every = std::max<std::int64_t>(1, Ns(scenario.log_period_s) / dt_ns);
  const std::int64_t limit_ns = Ns(trajectory.duration_s() + 10.0);
  sum.cable_count = m;
  sum.tension_min_n.assign(static_cast<std::size_t>(m), 1e300);
  sum.tension_max_n.assign(static_cast<std::size_t>(m), 0.0);
  sum.tension_bound_min_n = robot.cable.tension_min_n;
  sum.tension_bound_max_n = robot.cable.tension_max_n;

  double err_sq_sum = 0, angle_sq_sum = 0;
  // The run's Pc from 3 s after the last move on (every tick), for the residual motion.
  const double settle_from_s = trajectory.duration_s() - end_hold_s + 3.0;
  std::vector<Vector3> settling;
  std::int64_t err_count = 0;
  std::int64_t injected_ns = -1;
  std::int64_t finished_ns = -1;
  std::int64_t restart_ns = -1;
  Vector3 detection_com = Vector3::Zero();
  Vector3 previous_com = plant.center_of_mass_m(), previous_com_next = previous_com;
  std::uint64_t bits_last_log = 0;
  const Clock::time_point wall_start = Clock::now();
  Clock::duration plant_time{}, coordinator_time{}, winch_time{};
  auto note_injection = [&](std::int64_t t) {
    if (injected_ns < 0 || t < injected_ns) injected_ns = t;
  };
  for (const SensorFault& f : faults.sensors) note_injection(f.failure.from_ns);
  if (faults.bus.burst_length_ns > 0) note_injection(faults.bus.burst_from_ns);

  std::int64_t t = 0;
  int last_progress = -1;
  std::uint64_t realtime_misses = 0;
  for (std::int64_t k = 0;; ++k) {
    t = k * dt_ns;
    // Scheduled faults.
    if (faults.kill_node > 0 && t == faults.kill_at_ns) {
      pool->Kill(faults.kill_node);
      note_injection(t);
    }
    if (faults.kill_node > 0 && faults.restart_after_ns >= 0 && t == faults.kill_at_ns + faults.restart_after_ns) {
      const std::size_t n = static_cast<std::size_t>(faults.kill_node - 1);
      winch_frames_base[n] += reports[n].wire_frames;
      reports[n] = WinchReport{};
      coordinator_frames_at_start[n] = coordinator_can.meter().frames;
      if (!pool->Start(faults.kill_node, starts[n], &error)) return fail("restart: " + error);
      restart_ns = t;
    }
    if (t == faults.coordinator_stop_ns) {
      coordinator.GoSilent();
      note_injection(t);
    }
    if (faults.slack_node > 0 && t == faults.slack_at_ns) {
      plant.StartSlip(faults.slack_node - 1, faults.slip_length_m, 0.5);
      note_injection(t);
    }
    if (t == faults.overload_at_ns) {
      plant.SetMass(plant.config().body.mass_kg + faults.overload_kg);
      note_injection(t);
    }
    if (!scenario.mass_sweep_kg.empty() && coordinator.running_since_ns() >= 0) {
      plant.SetMass(masses.At(coordinator.trajectory_time_s(t)) + unplanned_mass_kg);
    }

    Clock::time_point c0 = Clock::now();
    plant.Sense(t, io.data());
    Clock::time_point c1 = Clock::now();
    coordinator_clock.SetNowNs(t);
    coordinator_can.Flush();
    std::uint64_t expected_winch_frames = 0;
    for (int i = 0; i < m; ++i) {
      expected_winch_frames += winch_frames_base[static_cast<std::size_t>(i)] + reports[static_cast<std::size_t>(i)].wire_frames;
    }
    if (!coordinator_lockstep.SyncTo(expected_winch_frames, 2'000'000'000)) {
      return fail("the coordinator did not receive the winches' frames of the last tick on " + options.bus_uri);
    }
    coordinator.Step(t);
    Clock::time_point c2 = Clock::now();
    std::uint64_t since_start[8];
    for (int i = 0; i < m; ++i) {
      since_start[i] = coordinator_can.meter().frames - coordinator_frames_at_start[static_cast<std::size_t>(i)];
    }
    if (!pool->StepAll(m, io.data(), since_start, reports.data(), &error)) return fail(error);
    Clock::time_point c3 = Clock::now();
    if (!plant.Step(dt_s, io.data(), &error)) {
      sum.error = error;
      break;
    }
    Clock::time_point c4 = Clock::now();
    plant_time += (c1 - c0) + (c4 - c3);
    coordinator_time += c2 - c1;
    winch_time += c3 - c2;

    // Metrics.
    const bool running = coordinator.phase() == coordinator::CoordinatorPhase::kRunning;
    const double traj_t = coordinator.trajectory_time_s(t);
    const coordinator::TrajectorySample target_sample = trajectory.Sample(traj_t);
    const Vector3 target = target_sample.position_m;
    const Vector3 reached = plant.center_of_mass_m();
    const double e = (reached - target).norm();
    if (running) {
      const double angle_deg =
          Eigen::AngleAxisd(target_sample.rotation.transpose() * plant.pose().rotation).angle() * (180.0 / M_PI);
      sum.tracking_max_mm = std::fmax(sum.tracking_max_mm, e * 1e3);
      sum.orientation_max_deg = std::fmax(sum.orientation_max_deg, angle_deg);
      err_sq_sum += e * e;
      angle_sq_sum += angle_deg * angle_deg;
      ++err_count;
    }
    previous_com_next = reached;
    if (coordinator.running_since_ns() >= 0 && traj_t >= settle_from_s) settling.push_back(reached);
    for (int i = 0; i < m; ++i) {
      const double tension = plant.cable(i).solution.tension_a_n;
      sum.tension_min_n[static_cast<std::size_t>(i)] = std::fmin(sum.tension_min_n[static_cast<std::size_t>(i)], tension);
      sum.tension_max_n[static_cast<std::size_t>(i)] = std::fmax(sum.tension_max_n[static_cast<std::size_t>(i)], tension);
    }
    if (injected_ns >= 0 && t >= injected_ns && sum.all_hold_latency_s < 0) {
      int stopped = 0, live = 0;
      for (int i = 0; i < m; ++i) {
        if (!pool->alive(i + 1)) continue;
        ++live;
        const std::uint8_t st = reports[static_cast<std::size_t>(i)].state;
        if (st == static_cast<std::uint8_t>(protocol::WinchState::kHold) ||
            st == static_cast<std::uint8_t>(protocol::WinchState::kFault)) {
          ++stopped;
        }
      }
      const double since = static_cast<double>(t - injected_ns) * 1e-9;
      if (stopped > 0 && sum.first_hold_latency_s < 0) sum.first_hold_latency_s = since;
      if (live > 0 && stopped == live) sum.all_hold_latency_s = since;
    }
    const std::int64_t first_fault = coordinator.first_fault_ns();
    if (first_fault >= 0) {
      if (sum.motion_after_detection_mm < 0) {
        detection_com = reached;
        sum.motion_after_detection_mm = 0;
        sum.speed_at_detection_m_per_s = (reached - previous_com).norm() / dt_s;
      }
      sum.motion_after_detection_mm = std::fmax(sum.motion_after_detection_mm, (reached - detection_com).norm() * 1e3);
    }
    if (restart_ns >= 0 && sum.restart_length_jump_mm < 0 && pool->alive(faults.kill_node)) {
      const WinchReport& r = reports[static_cast<std::size_t>(faults.kill_node - 1)];
      if (r.state == static_cast<std::uint8_t>(protocol::WinchState::kOperational)) {
        sum.restart_length_jump_mm =
            std::fabs(r.reference_length_m - plant.drum(faults.kill_node - 1).unstrained_length_m()) * 1e3;
      }
    }
    std::uint64_t bits = coordinator_can.meter().nominal_bits;
    for (int i = 0; i < m; ++i) bits += reports[static_cast<std::size_t>(i)].wire_bits;
    if (log && k % log_every == 0) {
      const double window_s = static_cast<double>(log_every) * dt_s;
      const double load = k == 0 ? 0.0 : static_cast<double>(bits - bits_last_log) / window_s / 1e6 * 100.0;
      bits_last_log = bits;
      std::FILE* f = log->file();
      std::fprintf(f, "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.2f", static_cast<double>(t) * 1e-9, target.x(),
                   target.y(), target.z(), reached.x(), reached.y(), reached.z(), e * 1e3, load);
      for (int i = 0; i < m; ++i) {
        const WinchReport& r = reports[static_cast<std::size_t>(i)];
        std::fprintf(f, ",%.6f,%.6f,%.2f,%.6f,%d", static_cast<double>(r.target_length_m),
                     plant.drum(i).unstrained_length_m(), plant.cable(i).solution.tension_a_n,
                     plant.cable(i).slope_a_rad, pool->alive(i + 1) ? r.state : -1);
      }
      std::fprintf(f, "\n");
    }
    if (options.progress) {
      const int pct = static_cast<int>(100.0 * static_cast<double>(t) / (trajectory.duration_s() * 1e9));
      if (pct != last_progress && pct % 5 == 0) {
        last_progress = pct;
        std::fprintf(stderr, "\r[%s] t = %6.2f s / %.1f s  %-9s  |e| = %6.2f mm", scenario.name.c_str(),
                     static_cast<double>(t) * 1e-9, trajectory.duration_s(), coordinator::PhaseName(coordinator.phase()),
                     e * 1e3);
      }
    }
    previous_com = previous_com_next;
    if (options.realtime) {
      // A tick whose work ended after its period is a missed control deadline of the simulated system.
      const Clock::time_point deadline = wall_start + std::chrono::nanoseconds(t + dt_ns);
      if (Clock::now() > deadline) ++realtime_misses;
      std::this_thread::sleep_until(deadline);
    }

    // The end: trajectory done, or a while after a fault (longer when a restart is scheduled).
    if (coordinator.done() && finished_ns < 0) finished_ns = t;
    if (finished_ns >= 0 && t - finished_ns >= Ns(0.2)) break;
    if (first_fault >= 0) {
      std::int64_t settle = first_fault + Ns(1.0);
      if (cc.recover_after_fault) settle = std::max(settle, faults.kill_at_ns + faults.restart_after_ns + Ns(2.0));
      if (faults.coordinator_stop_ns != kNever) settle = std::max(settle, faults.coordinator_stop_ns + Ns(1.0));
      if (t >= settle) break;
    } else if (faults.coordinator_stop_ns != kNever && t >= faults.coordinator_stop_ns + Ns(1.0)) {
      break;  // a silent coordinator reports nothing; the winches' states tell
    }
    if (t >= limit_ns) {
      sum.error = "the run did not finish within the trajectory's duration + 10 s";
      break;
    }
  }
  if (options.progress) std::fprintf(stderr, "\n");
  const double wall = Seconds(Clock::now() - wall_start);
  for (int i = 0; i < m; ++i) {
    const WinchReport& r = reports[static_cast<std::size_t>(i)];
    sum.final_winch_states.push_back(pool->alive(i + 1) ? r.state : -1);
    sum.final_winch_faults.push_back(protocol::ToString(static_cast<protocol::FaultCode>(r.fault)));
  }
  if (!options.can_log_path.empty()) {
    // The winches' frames of the last tick are on the bus but not yet read by the coordinator: log them too.
    std::uint64_t expected_winch_frames = 0;
    for (int i = 0; i < m; ++i) {
      expected_winch_frames += winch_frames_base[static_cast<std::size_t>(i)] + reports[static_cast<std::size_t>(i)].wire_frames;
    }
    coordinator_clock.SetNowNs(t);
    const bool drained = coordinator_lockstep.SyncTo(expected_winch_frames, 2'000'000'000);
    hal::CanFrame frame;
    while (coordinator_tap.Receive(frame) == hal::Status::kOk) {
    }
    if (!drained) sum.warnings.push_back("CAN log: the winches' frames of the last tick did not all arrive");
    if (!coordinator_tap.Close(&error)) sum.warnings.push_back(error);
    sum.can_log_frames = coordinator_tap.frames_logged();
  }
  pool->StopAll();

  sum.simulated_s = static_cast<double>(t + dt_ns) * 1e-9;
  sum.wall_s = wall;
  sum.realtime_factor = wall > 0 ? sum.simulated_s / wall : 0;
  sum.completed = coordinator.done();
  sum.tracking_rms_mm = err_count > 0 ? std::sqrt(err_sq_sum / static_cast<double>(err_count)) * 1e3 : 0;
  sum.orientation_rms_deg = err_count > 0 ? std::sqrt(angle_sq_sum / static_cast<double>(err_count)) : 0;
  sum.has_orientation = trajectory.has_orientation();
  sum.final_dx_mm = (plant.center_of_mass_m() - trajectory.waypoints().back()).norm() * 1e3;
  if (!settling.empty() && sum.completed) {
    sum.residual_motion_mm = 0;
    for (const Vector3& p : settling) {
      sum.residual_motion_mm = std::fmax(sum.residual_motion_mm, (p - plant.center_of_mass_m()).norm() * 1e3);
    }
  }
  if (calibration.solved()) {
    const coordinator::StiffnessEstimate& e = calibration.estimate();
    sum.stiffness_status = coordinator::StiffnessEstimateStatusName(e.status);
    sum.stiffness_message = calibration.message();
    sum.stiffness_factor = e.stiffness_factor;
    sum.stiffness_factor_sigma = e.stiffness_factor_sigma;
    sum.stiffness_residual_rms = e.residual_rms;
    sum.stiffness_samples = e.samples;
  }
  sum.nu_max = plan_nu_max;
  sum.eta_max = plan_eta_max;
  std::uint64_t bits = coordinator_can.meter().nominal_bits;
  sum.bus_frames = coordinator_can.meter().frames;
  sum.bus_dropped = coordinator_can.meter().dropped;
  sum.bus_duplicated = coordinator_can.meter().duplicated;
  for (int i = 0; i < m; ++i) {
    const WinchReport& r = reports[static_cast<std::size_t>(i)];
    bits += r.wire_bits;
    sum.bus_frames += winch_frames_base[static_cast<std::size_t>(i)] + r.wire_frames;
    sum.deadline_misses += r.deadline_misses;
  }
  sum.deadline_misses += realtime_misses;
  sum.bus_load_percent = static_cast<double>(bits) / sum.simulated_s / 1e6 * 100.0;
  for (const coordinator::FaultEvent& f : coordinator.faults()) {
    FaultRecord r;
    r.time_s = static_cast<double>(f.time_ns) * 1e-9;
    r.node = f.node;
    r.code = protocol::ToString(f.code);
    r.winch_code = f.winch_code == protocol::FaultCode::kNone ? "" : protocol::ToString(f.winch_code);
    r.detail = static_cast<double>(f.detail);
    sum.faults.push_back(r);
  }
  if (!plan_error.empty() && sum.error.empty() && !coordinator.faults().empty() &&
      coordinator.faults().front().code == protocol::FaultCode::kSetpointOutOfRange) {
    sum.error = "planning: " + plan_error;
  }
  sum.injected_at_s = injected_ns >= 0 ? static_cast<double>(injected_ns) * 1e-9 : -1;
  if (injected_ns >= 0 && !sum.faults.empty()) sum.detection_latency_s = sum.faults.front().time_s - sum.injected_at_s;
  sum.plant_s = Seconds(plant_time);
  sum.coordinator_s = Seconds(coordinator_time);
  sum.winches_s = Seconds(winch_time);
  if (!sum.error.empty()) return 2;
  if (!sum.faults.empty() || faults.coordinator_stop_ns != kNever || !sum.completed) return 1;
  return 0;
}

}  // namespace cdpr::sim
