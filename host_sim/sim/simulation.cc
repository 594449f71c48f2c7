#include "sim/simulation.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <thread>

#include "coordinator/coordinator_node.h"
#include "coordinator/setpoint_planner.h"
#include "coordinator/setpoint_stream.h"
#include "coordinator/trajectory.h"
#include "hal/host/bus.h"
#include "hal/sim/manual_clock.h"
#include "protocol/frames.h"
#include "robot/robot_model.h"
#include "sim/can_log.h"
#include "sim/csv_log.h"
#include "sim/fault_bus.h"
#include "sim/fault_schedule.h"
#include "sim/feedback_margin.h"
#include "sim/lockstep_can.h"
#include "sim/plant.h"
#include "sim/robust_margin.h"
#include "sim/run_metrics.h"
#include "sim/run_setup.h"
#include "sim/scenario_robot.h"
#include "sim/self_calibration_run.h"
#include "sim/tolerance_envelope.h"
#include "sim/winch_pool.h"
#include "winch/feedback_correction.h"

namespace cdpr::sim {
namespace {

using Clock = std::chrono::steady_clock;
using robot::Vector3;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
std::int64_t Ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

// Measured-tension feedback puts the tension sensor's noise into every length target, scaled by the
// model's dL0/dtbx. The winch's length reference follows the target's differences as a velocity, so white
// noise above a few um per 1 ms sample already keeps it at its acceleration limit (5 m/s^2: CoGiRo's
// 0.035 mm in 9 cycles of 10, docs/feedback_design.md); where the change per sample exceeds kMaxLengthNoiseM
// it lags into a tracking_error (the camera robot's 4 mm before its low-pass did).
constexpr double kMaxLengthNoiseM = 0.5e-3;

// The RMS gains of the winch's estimator (winch::UpdateEstimator, run here on an impulse) for white tension
// noise of unit variance: `level`, of the used tbx's deviation, and `step`, of its change from one sample to
// the next. The direct part w d e takes a new sample every cycle (level w d, step w d sqrt 2); the filtered
// part is stepped once per exchange period, its gains the roots of the sums of its squared impulse response
// and of the squared differences of it. The two are added as independent (they share the samples: an
// estimate).
struct NoiseGains {
  double level = 0;
  double step = 0;
};

NoiseGains EstimatorNoiseGains(const winch::EstimatorGains& gains) {
  winch::EstimatorState state;
  float input = 1.0f;
  double previous = 0, level = 0, step = 0;
  for (long k = 0; static_cast<double>(k) * gains.alpha <= 60; ++k) {  // until (1 - alpha)^k k < 1e-24
    state = winch::UpdateEstimator(input, gains, state);
    input = 0.0f;
    const double used = state.used_n;
    level += used * used;
    step += (used - previous) * (used - previous);
    previous = used;
  }
  const double direct = gains.direct;
  return NoiseGains{std::sqrt(direct * direct + level), std::sqrt(2 * direct * direct + step)};
}

std::string NoiseAmplificationWarning(const robot::RobotModel& robot, const coordinator::PosePlan& plan,
                                      const Scenario& s, const winch::WinchConfig& config) {
  const NoiseGains gains =
      EstimatorNoiseGains(winch::EstimatorGainsOf(config, static_cast<float>(1.0 / s.exchange_rate_hz)));
  double worst_m = 0, worst_slope = 0;
  int worst = -1;
  for (int i = 0; i < plan.cable_count; ++i) {
    double slope = 0;
    if (!coordinator::UnstrainedLengthPerForce(robot, plan.cable[static_cast<std::size_t>(i)], s.model, &slope))
      continue;
    const double noise_m = std::fabs(slope) * s.sensors.tension.noise_stddev * gains.step;
    if (noise_m > worst_m) {
      worst_m = noise_m;
      worst_slope = slope;
      worst = i;
    }
  }
  if (worst < 0 || worst_m <= kMaxLengthNoiseM) return "";
  char text[600];
  std::snprintf(text, sizeof text,
                "feedback %s: cable %d's dL0/dtbx is %.3f mm/N at the start, so the %.2f N tension-sensor noise "
                "changes the length target by %.2f mm RMS from one sample to the next (more than %.1f mm; its "
                "level %.2f mm RMS); the winches' length references may saturate and lag into a tracking_error "
                "fault. Use --feedback planned, a smaller feedback_direct_share or feedback_blend, or less sensor "
                "noise (docs/feedback_design.md)",
                s.feedback == winch::FeedbackUse::kBlend ? "blend" : "measured", worst + 1, worst_slope * 1e3,
                s.sensors.tension.noise_stddev, worst_m * 1e3, kMaxLengthNoiseM * 1e3,
                std::fabs(worst_slope) * s.sensors.tension.noise_stddev * gains.level * 1e3);
  return text;
}

// Per winch: its report of the last tick and its traffic on the bus, across a restart.
struct WinchLedger {
  std::array<WinchReport, coordinator::kMaxWinches> reports{};
  std::array<std::uint64_t, coordinator::kMaxWinches> frames_before_restart{};
  std::array<std::uint64_t, coordinator::kMaxWinches> coordinator_frames_at_start{};

  // Every frame the first `m` winches have put on the bus since the run started.
  std::uint64_t WinchFrames(int m) const {
    std::uint64_t frames = 0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(m); ++i)
      frames += frames_before_restart[i] + reports[i].wire_frames;
    return frames;
  }
  std::uint64_t WinchBits(int m) const {
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(m); ++i) bits += reports[i].wire_bits;
    return bits;
  }
  // Winch `node` starts afresh; the coordinator has sent `coordinator_frames` so far.
  void Restart(int node, std::uint64_t coordinator_frames) {
    const std::size_t n = static_cast<std::size_t>(node - 1);
    frames_before_restart[n] += reports[n].wire_frames;
    reports[n] = WinchReport{};
    coordinator_frames_at_start[n] = coordinator_frames;
  }
};

// The parts of one run wired together: the plant, the coordinator's bus endpoint (lockstep, CAN log tap,
// its send faults), the coordinator streaming the trajectory, the winches, the fault schedule, the metrics
// and the log. RunSimulation steps it tick by tick.
class SimulationRun {
 public:
  SimulationRun(const Scenario& scenario, const RunOptions& options, Summary* summary)
      : scenario_(scenario), options_(options), sum_(*summary), faults_(scenario.faults) {}

  // false: the run cannot start (the summary's error says why).
  bool SetUp();
  std::int64_t dt_ns() const { return dt_ns_; }

  // The stages of tick `t_ns`, in order. false: the run cannot go on (error set).
  bool ApplySchedule(std::int64_t t_ns);
  bool Coordinate(std::int64_t t_ns);
  bool StepWinches();
  bool StepPlant();  // false: the plant has no next state (error set), the run ends and is reported
  void Observe(std::int64_t k, std::int64_t t_ns);
  void Pace(std::int64_t t_ns);
  bool Over(std::int64_t t_ns);

  // After the last tick at `t_ns`: stops the winches and completes the summary. RunSimulation's result.
  int Finish(std::int64_t t_ns);

 private:
  bool Fail(const std::string& message) {
    sum_.error = message;
    return false;
  }
  bool BuildMotion();
  bool SampleTolerances();
  bool SetUpMotion();
  bool SetUpCalibration();
  bool SetUpPlant();
  bool SetUpCoordinator();
  bool CheckFeedback();
  bool CheckRobustFeedback(const robot::MassProperties& body);
  bool SetUpWinches();
  bool SetUpOutput();
  void ShowProgress(std::int64_t t_ns, double error_m);
  void FinishCanLog(std::int64_t t_ns);
  void SummarizeBus();

  Scenario scenario_;  // a copy: a tolerance sample makes its plant truth and events part of it
  const RunOptions& options_;
  Summary& sum_;
  FaultSchedule faults_;
  std::string error_;
  int m_ = 0;
  robot::RobotModel robot_;           // what the coordinator and the winches believe (a wrong EA0 if said)
  robot::RobotModel file_robot_;      // the scenario's robot file, on which the truth is built
  robot::RobotModel plant_robot_;     // the truth
  winch::WinchConfig shared_config_;  // the scenario's parameters for every winch
  double unplanned_mass_kg_ = 0;
  Motion motion_;
  std::unique_ptr<coordinator::SetpointStream> stream_;
  std::unique_ptr<coordinator::GaugeResidualMonitor> gauge_residual_;
  coordinator::StiffnessCalibration calibration_;  // EA0 at rest (scenario "stiffness_calibration")
  coordinator::PosePlan plan0_;
  std::optional<ToleranceEnvelope> envelope_;  // the robot's (scenario "tolerances"), if any
  bool stiffness_sent_ = false;                // the calibrated EA0 asked of the winches
  Plant plant_;
  hal::sim::ManualClock coordinator_clock_;
  std::unique_ptr<hal::host::HostCan> endpoint_;
  std::unique_ptr<LockstepCan> lockstep_;
  std::unique_ptr<CanLogTap> tap_;  // above the lockstep layer, below the send faults: every frame on the bus
  std::unique_ptr<FaultyCan> coordinator_can_;
  std::unique_ptr<coordinator::CoordinatorNode> coordinator_;
  std::unique_ptr<WinchPool> pool_;
  std::array<WinchStart, coordinator::kMaxWinches> starts_{};
  WinchLedger ledger_;
  std::array<WinchIo, coordinator::kMaxWinches> io_{};
  std::unique_ptr<CsvLog> log_;
  std::unique_ptr<RunMetrics> metrics_;
  std::unique_ptr<SelfCalibrationRun> self_calibration_;  // scenario "self_calibration"

  std::int64_t dt_ns_ = 0;
  double dt_s_ = 0;
  std::int64_t limit_ns_ = 0;
  std::int64_t finished_ns_ = -1;
  std::int64_t braked_ns_ = -1;  // every winch in hold or fault after the finish (a hold at rest settles first)
  int last_progress_ = -1;
  std::uint64_t realtime_misses_ = 0;
  Clock::time_point wall_start_;
  Clock::time_point c0_, c1_, c2_, c3_;
  Clock::duration plant_time_{}, coordinator_time_{}, winch_time_{};
};

bool SimulationRun::SetUp() {
  sum_ = Summary{};
  sum_.scenario = scenario_.name;
  sum_.bus_off_node = scenario_.faults.bus_off_node;
  sum_.bus_off_at_s = static_cast<double>(scenario_.faults.bus_off_at_ns) * 1e-9;
  sum_.bus_off_length_s = static_cast<double>(scenario_.faults.bus_off_length_ns) * 1e-9;
  sum_.model = coordinator::Name(scenario_.model);
  sum_.feedback = winch::Name(scenario_.feedback);
  sum_.bus = options_.bus_uri;
  sum_.mode = options_.make_winch_pool ? "images" : options_.winch_processes ? "processes" : "in-process";
  sum_.platform = scenario_.platform == PlatformModel::kQuasiStatic ? "quasi-static" : "dynamic";
  sum_.mass_kg = scenario_.mass_kg;
  if (!LoadScenarioRobot(scenario_, &file_robot_, &error_)) return Fail(error_);
  if (!LoadModelRobot(scenario_, file_robot_, &robot_, &error_)) return Fail(error_);
  if (std::string bad = ModelRobotRefusal(scenario_, robot_); !bad.empty()) return Fail(bad);
  sum_.model_robot = scenario_.model_robot_file;
  if (!ApplyWinchParameters(scenario_, &shared_config_, &error_)) return Fail(error_);
  m_ = robot_.cable_count;
  if (scenario_.self_calibration.enabled) {
    // Its poses become the scenario's path; it chooses them on the robot file alone.
    self_calibration_ = std::make_unique<SelfCalibrationRun>();
    const std::string& file = scenario_.robot_file;
    if (!self_calibration_->Prepare(&scenario_, robot_,
                                    file.find('/') == std::string::npos ? robot::SharedDataPath(file) : file,
                                    shared_config_, options_.out_dir, &error_)) {
      return Fail(error_);
    }
  }
  if (!BuildMotion() || !SampleTolerances()) return false;
  if (!PlantRobotOf(scenario_, file_robot_, &plant_robot_, &error_)) return Fail(error_);
  robot_.cable.axial_stiffness_n *= scenario_.model_axial_stiffness_factor;
  unplanned_mass_kg_ = scenario_.carried_mass_kg > 0 ? scenario_.carried_mass_kg - scenario_.mass_kg : 0.0;
  return SetUpMotion() && SetUpPlant() && SetUpCoordinator() && SetUpWinches() && SetUpOutput();
}

bool SimulationRun::BuildMotion() { return sim::BuildMotion(scenario_, robot_, &motion_, &error_) || Fail(error_); }

// The robot's tolerance envelope, when it has one (the robust margin reads it); a tolerance sample of it
// (scenario tolerance_seed) becomes the plant's truth and adds its events to the faults, timed inside the
// motion between the start and end holds.
bool SimulationRun::SampleTolerances() {
  const std::string path = ToleranceEnvelopePath(scenario_);
  if (!path.empty()) {
    envelope_.emplace();
    if (!LoadToleranceEnvelope(path, &*envelope_, &error_)) return Fail(error_);
  }
  if (!scenario_.tolerance_seed) return true;
  if (!envelope_) {
    return Fail("tolerance sample " + std::to_string(*scenario_.tolerance_seed) + ": robot '" + scenario_.robot_file +
                "' has no tolerance envelope beside it and the scenario names no 'tolerances'");
  }
  const ToleranceSample sample = DrawToleranceSample(*envelope_, scenario_.sensors, m_, *scenario_.tolerance_seed);
  const double motion_end_s = motion_.trajectory.duration_s() - motion_.end_hold_s;
  if (!ApplyToleranceSample(sample, scenario_.start_hold_s, motion_end_s, &scenario_, &error_)) return Fail(error_);
  faults_ = FaultSchedule(scenario_.faults);
  sum_.tolerance_sample_json = ToleranceSampleJson(sample, scenario_);
  return true;
}

bool SimulationRun::SetUpMotion() {
  // Before anything long is built or checked: the run's length, and faults inside it.
  if (std::string bad = CheckRunDuration(scenario_, motion_.trajectory.duration_s()); !bad.empty()) return Fail(bad);
  if (std::string bad = CheckFaultTimes(scenario_.faults, motion_.trajectory.duration_s()); !bad.empty())
    return Fail(bad);
  const coordinator::SetpointStreamConfig stream = StreamConfigOf(scenario_, shared_config_);
  stream_ = std::make_unique<coordinator::SetpointStream>(robot_, motion_.trajectory, motion_.masses, stream);
  if (!CheckMotion(scenario_, motion_, shared_config_, stream, *stream_, &plan0_, &error_)) return Fail(error_);
  return SetUpCalibration();
}

// The EA0 calibration samples the start hold (planned feedback uses no sensor, so it is refused then).
bool SimulationRun::SetUpCalibration() {
  const coordinator::StiffnessCalibrationConfig& config = scenario_.stiffness_calibration;
  if (std::string bad = CalibrationRefusal(scenario_); !bad.empty()) return Fail(bad);
  if (!calibration_.Init(robot_, config, &error_)) return Fail(error_);
  if (!calibration_.enabled()) return true;
  if (config.duration_s + config.ramp_s > scenario_.start_hold_s) {
    return Fail("stiffness_calibration: duration_s + ramp_s = " + std::to_string(config.duration_s + config.ramp_s) +
                " s must fit in start_hold_s = " + std::to_string(scenario_.start_hold_s) +
                " s (the platform must be at rest)");
  }
  stream_->AttachCalibration(&calibration_, plan0_.pose);
  return true;
}

// The plant starts at rest where the first plan puts it.
bool SimulationRun::SetUpPlant() {
  const PlantConfig config =
      PlantConfigOf(scenario_, file_robot_, plant_robot_, motion_.masses.At(0) + unplanned_mass_kg_);
  double lengths0[coordinator::kMaxWinches];
  for (int i = 0; i < m_; ++i) lengths0[i] = plan0_.cable[static_cast<std::size_t>(i)].unstrained_length_m;
  if (!plant_.Init(config, plan0_.pose, lengths0, &error_)) return Fail(error_);
  if (self_calibration_) {
    double zero_lengths[coordinator::kMaxWinches];
    for (int i = 0; i < m_; ++i) zero_lengths[i] = plant_.length_at_zero_m(i);
    self_calibration_->SetTruth(plant_robot_, scenario_, zero_lengths);
  }
  sum_.damping = DampingUsedOf(plant_, 1.0 / scenario_.control_rate_hz);
  return faults_.ArmSensors(m_, &plant_, &error_) || Fail(error_);
}

// The coordinator's bus endpoint: lockstep delivery of the winches' frames, its own send faults.
bool SimulationRun::SetUpCoordinator() {
  hal::host::BusOptions bus_options;
  bus_options.clock = &coordinator_clock_;
  endpoint_ = hal::host::OpenBus(options_.bus_uri, error_, bus_options);
  if (!endpoint_) return Fail(error_);
  lockstep_ = std::make_unique<LockstepCan>(*endpoint_, &IsWinchFrame);
  tap_ = std::make_unique<CanLogTap>(*lockstep_, coordinator_clock_);
  if (!options_.can_log_path.empty() && !tap_->Open(options_.can_log_path, "can0", &error_)) return Fail(error_);
  coordinator_can_ =
      std::make_unique<FaultyCan>(*tap_, coordinator_clock_, faults_.BusFaultsOf(0), StreamSeed(scenario_.seed, 0, 3));
  coordinator::CoordinatorConfig cc = CoordinatorConfigOf(scenario_, m_, shared_config_);
  cc.recover_after_fault = faults_.recover_after_fault();
  if (!CheckFeedback()) return false;
  coordinator_ = std::make_unique<coordinator::CoordinatorNode>(cc, *coordinator_can_, stream_->AsSource(),
                                                                motion_.trajectory.duration_s());
  stream_->AttachFeedback(coordinator_.get());
  // The gauges are cross-checked where a loop uses them; with planned feedback the check only estimates a lost
  // gauge's cable (CoordinatorConfig::cross_check_names_gauges).
  if (scenario_.gauge_cross_check) {
    gauge_residual_ = std::make_unique<coordinator::GaugeResidualMonitor>(
        GaugeResidualConfigOf(scenario_, envelope_ ? &*envelope_ : nullptr, robot_));
    stream_->AttachGaugeResidual(gauge_residual_.get());
    coordinator_->AttachGaugeCheck(stream_->AsGaugeCheck());
  }
  return true;
}

// Feedback from measured tensions: the estimator's margin on this plant at the start pose and mass
// (docs/feedback_design.md), and the sensor noise it puts into the length targets.
bool SimulationRun::CheckFeedback() {
  if (scenario_.feedback == winch::FeedbackUse::kPlannedTension) return true;
  if (scenario_.platform == PlatformModel::kDynamic) {
    robot::MassProperties body = robot_.platform;
    body.mass_kg = motion_.masses.At(0);
    FeedbackMargin margin;
    const std::string refusal = CheckFeedbackMargin(robot_, body, plan0_, scenario_, shared_config_, &margin, &error_);
    sum_.feedback_damping_ratio = margin.least_damping_ratio;
    if (!refusal.empty() && !scenario_.allow_unstable_feedback) return Fail(refusal);
    if (!CheckRobustFeedback(body)) return false;
  }
  const std::string w = NoiseAmplificationWarning(robot_, plan0_, scenario_, shared_config_);
  if (!w.empty()) {
    sum_.warnings.push_back(w);
    if (options_.progress) std::fprintf(stderr, "cdpr_sim: warning: %s\n", w.c_str());
  }
  return true;
}

// The same margin over the corners of the robot's tolerance envelope, when it has one: what a real machine's
// stiffness and mass may be while the winches and the coordinator keep the nominal model.
bool SimulationRun::CheckRobustFeedback(const robot::MassProperties& body) {
  if (!envelope_) return true;
  RobustMargin robust;
  const FeedbackLoopParameters p = LoopParametersOf(scenario_, shared_config_);
  if (!ComputeRobustFeedbackMargin(robot_, body, plan0_, p, *envelope_, &robust, &error_)) return Fail(error_);
  sum_.robust_feedback_damping_ratio = robust.worst.least_damping_ratio;
  sum_.robust_feedback_corner = robust.corner;
  if (robust.worst.least_damping_ratio >= kMinFeedbackDampingRatio || scenario_.allow_unstable_feedback) return true;
  char text[200];
  std::snprintf(text, sizeof text, "%.4f at %.2f Hz", robust.worst.least_damping_ratio, robust.worst.frequency_hz);
  return Fail("feedback: over the tolerances of '" + envelope_->source_name +
              "' the linearised closed loop's least damping ratio at " + "the start pose is " + text + " at " +
              robust.corner + " (" + std::to_string(robust.corners) + " corners), below the " +
              std::to_string(kMinFeedbackDampingRatio).substr(0, 4) +
              " the simulator accepts: lower feedback_direct_share or feedback_bandwidth_hz, raise the scenario's " +
              "internal_force_gain (docs/robustness.md), or give the robot tighter tolerances");
}

bool SimulationRun::SetUpWinches() {
  pool_ = options_.make_winch_pool   ? options_.make_winch_pool()
          : options_.winch_processes ? MakeProcessPool(options_.winch_executable)
                                     : MakeInProcessPool();
  for (int i = 0; i < m_; ++i) {
    WinchStart& s = starts_[static_cast<std::size_t>(i)];
    s.config = MakeWinchConfig(robot_, i, scenario_, plant_.length_at_zero_m(i));
    if (!ApplyWinchParameters(scenario_, &s.config, &error_)) return Fail(error_);
    s.faults = faults_.BusFaultsOf(i + 1);
    s.seed = StreamSeed(scenario_.seed, static_cast<std::uint64_t>(i) + 1, 3);
    std::snprintf(s.bus_uri, sizeof s.bus_uri, "%s", options_.bus_uri.c_str());
    if (!pool_->Start(i + 1, s, &error_)) return Fail(error_);
  }
  return true;
}

bool SimulationRun::SetUpOutput() {
  dt_ns_ = Ns(1.0 / scenario_.control_rate_hz);
  dt_s_ = static_cast<double>(dt_ns_) * 1e-9;
  limit_ns_ =
      Ns(motion_.trajectory.duration_s() + 10.0 + (self_calibration_ ? self_calibration_->second_phase_s() : 0.0)) +
      faults_.recovery_allowance_ns(coordinator::CoordinatorConfig{}.resume_ramp_s);
  if (!options_.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(options_.out_dir, ec);
    log_ = std::make_unique<CsvLog>();
    const std::int64_t log_every = std::max<std::int64_t>(1, Ns(scenario_.log_period_s) / dt_ns_);
    if (!log_->Open(options_.out_dir + "/log.csv", m_, log_every, dt_s_)) {
      return Fail("cannot write " + options_.out_dir + "/log.csv");
    }
  }
  // The residual motion counts from kRestAfterMoveS after the last move on.
  const double settle_from_s = motion_.trajectory.duration_s() - motion_.end_hold_s + kRestAfterMoveS;
  metrics_ = std::make_unique<RunMetrics>(&sum_, m_, robot_.cable.tension_min_n, robot_.cable.tension_max_n,
                                          settle_from_s, dt_s_, plant_.center_of_mass_m());
  wall_start_ = Clock::now();
  return true;
}

bool SimulationRun::ApplySchedule(std::int64_t t_ns) {
  const FaultSchedule::Restart restart = [this](int node, std::string* error) {
    ledger_.Restart(node, coordinator_can_->meter().frames);
    if (pool_->Start(node, starts_[static_cast<std::size_t>(node - 1)], error)) return true;
    *error = "restart: " + *error;
    return false;
  };
  if (!faults_.Apply(t_ns, *pool_, *coordinator_, plant_, restart, &error_)) return Fail(error_);
  if (!scenario_.mass_sweep_kg.empty() && coordinator_->running_since_ns() >= 0) {
    plant_.SetMass(motion_.masses.At(coordinator_->trajectory_time_s(t_ns)) + unplanned_mass_kg_);
  }
  return true;
}

// The plant's sensors at t, then the coordinator once it has every winch frame of the last tick.
bool SimulationRun::Coordinate(std::int64_t t_ns) {
  c0_ = Clock::now();
  plant_.Sense(t_ns, io_.data());
  c1_ = Clock::now();
  coordinator_clock_.SetNowNs(t_ns);
  coordinator_can_->Flush();
  if (!lockstep_->SyncTo(ledger_.WinchFrames(m_), 2'000'000'000)) {
    return Fail("the coordinator did not receive the winches' frames of the last tick on " + options_.bus_uri);
  }
  // The calibrated EA0 goes to every winch once the calibration is accepted: the firmware takes it while
  // operational, entering it without a step in the length (winch_controller.h), so the winches' correction
  // has the loop gain the coordinator's corrected model has.
  if (calibration_.accepted() && !stiffness_sent_) {
    for (int i = 0; i < m_; ++i) {
      coordinator_->RequestParameterWrite(i + 1, protocol::ParameterKey::kCableAxialStiffnessN,
                                          static_cast<float>(calibration_.estimate().axial_stiffness_n));
    }
    stiffness_sent_ = true;
  }
  if (self_calibration_) {
    if (!self_calibration_->Step(t_ns, *coordinator_, *coordinator_can_, plant_, &error_)) return Fail(error_);
  } else {
    coordinator_->Step(t_ns);
  }
  c2_ = Clock::now();
  return true;
}

bool SimulationRun::StepWinches() {
  std::uint64_t since_start[coordinator::kMaxWinches];
  for (std::size_t i = 0; i < static_cast<std::size_t>(m_); ++i) {
    since_start[i] = coordinator_can_->meter().frames - ledger_.coordinator_frames_at_start[i];
  }
  if (!pool_->StepAll(m_, io_.data(), since_start, ledger_.reports.data(), &error_)) return Fail(error_);
  c3_ = Clock::now();
  return true;
}

bool SimulationRun::StepPlant() {
  if (!plant_.Step(dt_s_, io_.data(), &error_)) {
    sum_.error = error_;
    return false;
  }
  const Clock::time_point c4 = Clock::now();
  plant_time_ += (c1_ - c0_) + (c4 - c3_);
  coordinator_time_ += c2_ - c1_;
  winch_time_ += c3_ - c2_;
  return true;
}

void SimulationRun::Observe(std::int64_t k, std::int64_t t_ns) {
  // A self-calibration's second coordinator, once it has the bus, streams its own trajectory.
  const coordinator::CoordinatorNode* second = self_calibration_ ? self_calibration_->second() : nullptr;
  const coordinator::CoordinatorNode& active = second != nullptr ? *second : *coordinator_;
  const double traj_t = active.trajectory_time_s(t_ns);
  const coordinator::TrajectorySample target =
      (second != nullptr ? self_calibration_->second_trajectory() : motion_.trajectory).Sample(traj_t);
  TickView tick;
  tick.t_ns = t_ns;
  tick.running = active.phase() == coordinator::CoordinatorPhase::kRunning;
  tick.trajectory_started = active.running_since_ns() >= 0;
  tick.trajectory_time_s = traj_t;
  tick.target = &target;
  tick.plant = &plant_;
  tick.pool = pool_.get();
  tick.reports = ledger_.reports.data();
  tick.injected_ns = faults_.injected_ns();
  tick.first_fault_ns = active.first_fault_ns();
  tick.restart_ns = faults_.restart_ns();
  tick.restarted_node = faults_.restarted_node();
  tick.rejoined_ns = coordinator_->rejoined_ns();
  tick.resumed_ns = coordinator_->resumed_ns();
  metrics_->Observe(tick);
  const Vector3 reached = plant_.center_of_mass_m();
  const double e = (reached - target.position_m).norm();
  if (log_) {
    const std::uint64_t bits = coordinator_can_->meter().nominal_bits + ledger_.WinchBits(m_);
    log_->Tick(k, t_ns, target.position_m, reached, e, bits, plant_, *pool_, ledger_.reports.data());
  }
  if (options_.progress) ShowProgress(t_ns, e);
}

void SimulationRun::ShowProgress(std::int64_t t_ns, double error_m) {
  const int pct = static_cast<int>(100.0 * static_cast<double>(t_ns) / (motion_.trajectory.duration_s() * 1e9));
  if (pct != last_progress_ && pct % 5 == 0) {
    last_progress_ = pct;
    std::fprintf(stderr, "\r[%s] t = %6.2f s / %.1f s  %-9s  |e| = %6.2f mm", scenario_.name.c_str(),
                 static_cast<double>(t_ns) * 1e-9, motion_.trajectory.duration_s(),
                 coordinator::Name(coordinator_->phase()), error_m * 1e3);
  }
}

// A tick whose work ended after its period is a missed control deadline of the simulated system.
void SimulationRun::Pace(std::int64_t t_ns) {
  if (!options_.realtime) return;
  const Clock::time_point deadline = wall_start_ + std::chrono::nanoseconds(t_ns + dt_ns_);
  if (Clock::now() > deadline) ++realtime_misses_;
  std::this_thread::sleep_until(deadline);
}

// The end: trajectory done, or a while after a fault (fault_schedule.h), or the time limit.
bool SimulationRun::Over(std::int64_t t_ns) {
  const bool calibrated = !self_calibration_ || self_calibration_->done();
  if (coordinator_->done() && calibrated && finished_ns_ < 0) finished_ns_ = t_ns;
  // The run ends 0.2 s after every drum braked; a winch that never says so (dead) ends it 1 s after the finish.
  if (finished_ns_ >= 0 && braked_ns_ < 0 && (coordinator_->all_holding() || t_ns - finished_ns_ >= Ns(1.0))) {
    braked_ns_ = t_ns;
  }
  if (braked_ns_ >= 0 && t_ns - braked_ns_ >= Ns(0.2)) return true;
  const FaultSchedule::Stops stops{coordinator_->first_fault_ns(), coordinator_->last_fault_ns(),
                                   coordinator_->rejoined_ns(), coordinator_->resumed_ns()};
  if (faults_.RunOver(t_ns, stops)) return true;
  if (t_ns >= limit_ns_) {
    sum_.error =
        "the run did not finish within the trajectory's duration + 10 s (and a scheduled recovery's "
        "allowance: the time down + 10 s + half the resume ramp)";
    return true;
  }
  return false;
}

int SimulationRun::Finish(std::int64_t t_ns) {
  if (options_.progress) std::fprintf(stderr, "\n");
  const double wall = Seconds(Clock::now() - wall_start_);
  for (int i = 0; i < m_; ++i) {
    const WinchReport& r = ledger_.reports[static_cast<std::size_t>(i)];
    sum_.final_winch_states.push_back(pool_->alive(i + 1) ? r.state : -1);
    sum_.final_winch_faults.push_back(protocol::Name(static_cast<protocol::FaultCode>(r.fault)));
    sum_.bus_off_counts.push_back(coordinator_->winch(i + 1).bus_off_count);
  }
  if (!options_.can_log_path.empty()) FinishCanLog(t_ns);
  pool_->StopAll();

  sum_.simulated_s = static_cast<double>(t_ns + dt_ns_) * 1e-9;
  sum_.wall_s = wall;
  sum_.realtime_factor = wall > 0 ? sum_.simulated_s / wall : 0;
  sum_.completed = coordinator_->done() && (!self_calibration_ || self_calibration_->done());
  if (sum_.completed && braked_ns_ >= 0 && coordinator_->all_holding()) {
    sum_.hold_settle_s = static_cast<double>(braked_ns_ - finished_ns_) * 1e-9;
  }
  if (self_calibration_) {
    sum_.self_calibration_json = self_calibration_->ReportJson();
    sum_.self_calibration_text = self_calibration_->ReportText();
    if (!self_calibration_->ok()) {
      sum_.calibration_refused = "self_calibration: " + (self_calibration_->refusal().empty()
                                                             ? std::string("the run ended before it was verified")
                                                             : self_calibration_->refusal());
    }
  }
  sum_.has_orientation = motion_.trajectory.has_orientation();
  sum_.final_dx_mm = (plant_.center_of_mass_m() - motion_.trajectory.waypoints().back()).norm() * 1e3;
  if (calibration_.solved()) {
    const coordinator::StiffnessEstimate& e = calibration_.estimate();
    sum_.stiffness_status = coordinator::Name(e.status);
    sum_.stiffness_message = calibration_.message();
    sum_.stiffness_factor = e.stiffness_factor;
    sum_.stiffness_factor_sigma = e.stiffness_factor_sigma;
    sum_.stiffness_residual_rms = e.residual_rms;
    sum_.stiffness_samples = e.samples;
  }
  if (stiffness_sent_) {
    sum_.stiffness_written = 0;
    for (int i = 0; i < m_; ++i) {
      const coordinator::ParameterWrite& w = coordinator_->parameter_write(i + 1);
      if (w.answered && w.status == protocol::ParameterStatus::kOk) {
        ++*sum_.stiffness_written;
      } else {
        sum_.stiffness_write_refusals.push_back(
            "winch " + std::to_string(i + 1) + ": " +
            (w.answered ? std::string(protocol::Name(w.status)) : std::string(w.gave_up ? "no answer" : "pending")));
      }
    }
  }
  if (calibration_.enabled() && !calibration_.accepted()) {
    sum_.calibration_refused = calibration_.solved()
                                   ? std::string(coordinator::Name(calibration_.estimate().status)) +
                                         (calibration_.message().empty() ? "" : ": " + calibration_.message())
                                   : std::string("no estimate: the run ended before the calibration's samples were in");
  }
  sum_.nu_max = stream_->nu_max();
  sum_.eta_max = stream_->eta_max();
  SummarizeBus();
  std::vector<coordinator::FaultEvent> faults = coordinator_->faults();
  if (self_calibration_ && self_calibration_->second() != nullptr) {
    const std::vector<coordinator::FaultEvent>& more = self_calibration_->second()->faults();
    faults.insert(faults.end(), more.begin(), more.end());
  }
  sum_.gauge_fallbacks = GaugeFallbackRecordsOf(*coordinator_);
  if (std::isfinite(stream_->fallback_mass_kg())) sum_.fallback_mass_kg = stream_->fallback_mass_kg();
  for (const coordinator::FaultEvent& f : faults) {
    FaultRecord r;
    r.time_s = static_cast<double>(f.time_ns) * 1e-9;
    r.node = f.node;
    r.code = protocol::Name(f.code);
    r.winch_code = f.winch_code == protocol::FaultCode::kNone ? "" : protocol::Name(f.winch_code);
    r.detail = static_cast<double>(f.detail);
    sum_.faults.push_back(r);
  }
  if (!stream_->plan_error().empty() && sum_.error.empty() && !coordinator_->faults().empty() &&
      coordinator_->faults().front().code == protocol::FaultCode::kSetpointOutOfRange) {
    sum_.error = "planning: " + stream_->plan_error();
  }
  metrics_->Finish(plant_, sum_.completed, faults_.injected_ns(), motion_.trajectory.waypoints().back());
  sum_.plant_s = Seconds(plant_time_);
  sum_.coordinator_s = Seconds(coordinator_time_);
  sum_.winches_s = Seconds(winch_time_);
  if (!sum_.error.empty()) return 2;
  if (!sum_.faults.empty() || faults_.coordinator_stops() || !sum_.completed) return 1;
  const bool degraded =
      !sum_.calibration_refused.empty() || !sum_.stiffness_write_refusals.empty() || !sum_.gauge_fallbacks.empty();
  return degraded ? 3 : 0;
}

// The winches' frames of the last tick are on the bus but not yet read by the coordinator: log them too.
void SimulationRun::FinishCanLog(std::int64_t t_ns) {
  coordinator_clock_.SetNowNs(t_ns);
  const bool drained = lockstep_->SyncTo(ledger_.WinchFrames(m_), 2'000'000'000);
  hal::CanFrame frame;
  while (tap_->Receive(frame) == hal::Status::kOk) {
  }
  if (!drained) sum_.warnings.push_back("CAN log: the winches' frames of the last tick did not all arrive");
  if (!tap_->Close(&error_)) sum_.warnings.push_back(error_);
  sum_.can_log_frames = tap_->frames_logged();
}

void SimulationRun::SummarizeBus() {
  const BusMeter& meter = coordinator_can_->meter();
  sum_.bus_frames = meter.frames + ledger_.WinchFrames(m_);
  sum_.bus_dropped = meter.dropped;
  sum_.bus_duplicated = meter.duplicated;
  for (std::size_t i = 0; i < static_cast<std::size_t>(m_); ++i)
    sum_.deadline_misses += ledger_.reports[i].deadline_misses;
  sum_.deadline_misses += realtime_misses_;
  const std::uint64_t bits = meter.nominal_bits + ledger_.WinchBits(m_);
  sum_.bus_load_percent = static_cast<double>(bits) / sum_.simulated_s / 1e6 * 100.0;
}

}  // namespace

// The tick loop: scheduled faults and load, the plant's sensors, the coordinator, the winches, the plant's
// dynamics, then what is measured and logged.
int RunSimulation(const Scenario& scenario, const RunOptions& options, Summary* summary) {
  SimulationRun run(scenario, options, summary);
  if (!run.SetUp()) return 2;
  std::int64_t t = 0;
  for (std::int64_t k = 0;; ++k) {
    t = k * run.dt_ns();
    if (!run.ApplySchedule(t) || !run.Coordinate(t) || !run.StepWinches()) return 2;
    if (!run.StepPlant()) break;
    run.Observe(k, t);
    run.Pace(t);
    if (run.Over(t)) break;
  }
  return run.Finish(t);
}

}  // namespace cdpr::sim
