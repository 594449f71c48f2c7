// A simulation scenario: the robot, the load, the motion, the models and the faults to inject. Built-in
// scenarios are JSON files in host_sim/sim/scenarios/ (cogiro-trajectory, cogiro-table1,
// cogiro-payload-sweep); any file of the same form can be given instead (docs/simulation.md lists the keys).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "coordinator/pose_csv.h"
#include "coordinator/setpoint_planner.h"
#include "coordinator/stiffness_calibration.h"
#include "coordinator/trajectory.h"
#include "sim/fault_bus.h"
#include "sim/plant.h"
#include "sim/plant_errors.h"
#include "sim/self_calibration_config.h"
#include "sim/sensor_model.h"
#include "winch/config.h"

namespace cdpr::sim {

inline constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

struct SensorFault {
  int node = 0;  // 1..kMaxWinches
  enum class Channel { kTension, kSlope } channel = Channel::kTension;
  SensorFailureSpec failure;
};

struct FaultPlan {
  BusFaultSpec bus;   // on every node's sends (or only on bus_node's when > 0)
  int bus_node = 0;   // 0: all nodes incl. the coordinator; 1..kMaxWinches: that winch only
  int kill_node = 0;  // a winch killed (its process, or its controller in-process) ...
  std::int64_t kill_at_ns = kNever;
  std::int64_t restart_after_ns = -1;   // ... and restarted after this long (< 0: never)
  int bus_off_node = 0;                 // this winch's CAN controller bus off ...
  std::int64_t bus_off_at_ns = kNever;  // ... from then ...
  std::int64_t bus_off_length_ns = 0;   // ... this long, then back (the coordinator restarts the run)
  std::int64_t coordinator_stop_ns = kNever;
  std::vector<SensorFault> sensors;
  int slack_node = 0;  // this drum's coupling slips: pays out slip_length_m at slip speed
  std::int64_t slack_at_ns = kNever;
  double slip_length_m = 0.3;
  std::int64_t overload_at_ns = kNever;  // an extra load hangs on the platform from then on
  double overload_kg = 0;

  bool any() const;
};

inline std::array<double, kMaxWinches> UnitFactors() {
  std::array<double, kMaxWinches> f{};
  f.fill(1.0);
  return f;
}

struct Scenario {
  std::string name;
  std::string robot_file = "cogiro.json";  // in CDPR_SHARED_DATA_DIR unless a path
  // Data the robot file lacks, stated by the scenario (the camera robot: inextensible cables, no winch).
  double axial_stiffness_n = 0;  // > 0: the cables' EA0 used by the firmware and the plant instead
  std::string winch_robot_file;  // non-empty: drum data from this robot file's "winch"
  // "model_robot": the robot file the coordinator and the winches use, say one a self-calibration wrote (its
  // exit points, each cable's EA0, each drum's encoder zero); the plant stays `robot_file` and its truth.
  // Empty: both use `robot_file`.
  std::string model_robot_file;
  // Firmware parameters (winch/config.h field names = protocol ParameterKey names) set for every winch.
  std::vector<std::pair<std::string, double>> winch_parameters;
  double mass_kg = 500;  // platform + payload, at the platform's CAD centre of mass
  // What the plant really carries when it is not what the coordinator plans with (0: mass_kg); and the
  // factor on EA0 in the coordinator's and the winches' models (the plant keeps the robot file's EA0).
  double carried_mass_kg = 0;
  double model_axial_stiffness_factor = 1;
  std::vector<robot::Vector3> waypoints_com_m;
  // trajectory_csv: the user's poses of P with orientation (coordinator/pose_csv.h), played instead of
  // waypoints, after a feasibility check of the whole trajectory (coordinator/trajectory_check.h).
  std::string trajectory_csv;
  std::vector<coordinator::PoseSample> poses;
  coordinator::ProfileLimits limits;
  double dwell_s = 0, start_hold_s = 0.5, end_hold_s = 1.0;
  // The bound on the run's simulated duration (start hold + motion + dwells + end hold + mass sweep steps),
  // checked once the trajectory is built and before anything runs (CheckRunDuration): a typo such as
  // end_hold_s 1e9 or velocity_max_m_per_s 1e-9 is refused instead of running for ever. cdpr_sim
  // --max-duration S overrides it.
  double max_duration_s = 600;
  // Payload sweep: the mass steps through these values, one per waypoint-free hold of sweep_step_s.
  std::vector<double> mass_sweep_kg;
  double sweep_step_s = 3.0;
  coordinator::LengthModel model = coordinator::LengthModel::kOrder3;
  winch::FeedbackUse feedback = winch::FeedbackUse::kMeasuredTension;
  double internal_force_gain = 0.5;  // coordinator's null-space regulation with measured feedback (0: off)
  double control_rate_hz = 1000;
  double exchange_rate_hz = 250;
  PlatformModel platform = PlatformModel::kDynamic;
  // The dynamic platform's damping (a stand-in for the structure's; an unplanned drag in motion).
  double linear_damping_n_s_per_m = 2000;
  double angular_damping_n_m_s = 2000;
  // The dynamic platform's cables (sim/plant_cables.h) and what damps it: empty, the linear drag above on
  // quasi-static cables and air drag (robot file "damping") on lumped ones.
  PlantCables plant_cables = PlantCables::kQuasiStatic;
  std::optional<PlatformDamping> platform_damping;
  // The damping the plant uses: platform_damping, else the default of the cables.
  PlatformDamping PlatformDampingUsed() const {
    return platform_damping.value_or(plant_cables == PlantCables::kLumped ? PlatformDamping::kAir
                                                                          : PlatformDamping::kLinear);
  }
  // With the dynamic platform the coordinator plans the tensions for m a + weight (setpoint_planner.h).
  bool plan_inertial_force = true;
  // Run a dynamic platform whose feedback configuration the margin check refuses (sim/feedback_margin.h)
  // anyway: for demonstrating the instability, not for use.
  bool allow_unstable_feedback = false;
  // The gauges cross-checked through the platform's statics (coordinator/gauge_residual_monitor.h) where
  // measured tensions are used; false: not.
  bool gauge_cross_check = true;
  // A gauge the coordinator names (noisy, or inconsistent with the others) falls back to planned tension on
  // its winch and the run goes on, degraded (cdpr_sim's exit 3); false: the run stops in hold on it.
  bool gauge_fallback = true;
  PlantSensorSpecs sensors;
  // "stiffness_calibration": {"duration_s", "ramp_s", and the estimator's parameters}: with blend or measured
  // feedback the coordinator fits EA0 to the winches' feedback over the start hold and plans with the
  // estimate (coordinator/stiffness_calibration.h). Off by default; the noise defaults to the sensors'.
  coordinator::StiffnessCalibrationConfig stiffness_calibration;
  // "self_calibration": the run holds at poses chosen for observability, solves for the exit points, encoder
  // zeros and EA0 from the winches' feedback, writes them to the winches and verifies at held-out poses
  // (sim/self_calibration_run.h). Its poses are the path: no waypoints or trajectory_csv with it.
  SelfCalibrationConfig self_calibration;
  double log_period_s = 0.01;
  std::uint64_t seed = 1;
  FaultPlan faults;
  // "tolerances": the robot's tolerance envelope (sim/tolerance_envelope.h; "": the file beside the robot
  // file, if any), and the sample of it that is the plant's truth (cdpr_sim --tolerance-sample; empty: none).
  std::string tolerances_file;
  std::optional<std::uint64_t> tolerance_seed;
  // "tolerance_events": false keeps a sample's restart and gauge failure out of the run (its truth stays),
  // for a run that measures the machine rather than rides it out, such as a self-calibration.
  bool tolerance_events = true;
  // The plant's truth where it is not the robot file's and `sensors` (ApplyToleranceSample sets them).
  std::array<double, kMaxWinches> plant_axial_stiffness_factor = UnitFactors();
  bool per_winch_sensors = false;
  std::array<WinchSensorTruth, kMaxWinches> winch_sensors{};
  // "plant_errors": the plant's exit points, encoder zeros, EA0 and weight per cable where they are not the
  // robot file's (sim/plant_errors.h); on top of a tolerance sample when there is one.
  PlantErrors plant_errors;
};

// Loads a scenario JSON file. false with `error` naming the key or value at fault.
bool LoadScenario(const std::string& path, Scenario* out, std::string* error);
// The same from the file's text; `source_name` (the path) is the default name and starts every message.
bool ParseScenario(std::string_view json_text, const std::string& source_name, Scenario* out, std::string* error);
// " (did you mean 'x'?)" with the entry of `known` nearest to `key` (edit distance <= max(2, |key| / 3), or
// `key` plus a unit suffix), else " (known: a, b, ...)"; "" when `known` is empty.
std::string DidYouMean(std::string_view key, const std::vector<std::string_view>& known);
// "" when the scenario's feedback can use its stiffness_calibration; else why not (planned feedback uses no
// sensor). The loader checks it, and the simulation again after a command line's overrides.
std::string CalibrationRefusal(const Scenario& s);
// "" when the scenario's model_robot (loaded as `model`) can drive its run; else why not: with a
// self-calibration, or each cable's own EA0 beside stiffness_calibration's one.
std::string ModelRobotRefusal(const Scenario& s, const robot::RobotModel& model);
// "" when the scenario's plant_cables fit its platform; else why not. Checked by the loader and again after a
// command line's overrides.
std::string PlantCablesRefusal(const Scenario& s);
// "" when a trajectory of `duration_s` fits in s.max_duration_s (equal fits); else a message naming the
// duration, the bound and the key that makes the run long.
std::string CheckRunDuration(const Scenario& s, double duration_s);
// "" when every fault of `faults` starts before the run's end at `duration_s`; else a message naming the
// command-line option of the first that does not.
std::string CheckFaultTimes(const FaultPlan& faults, double duration_s);
// The path of a built-in scenario by name ("" when there is none).
std::string BuiltInScenarioPath(const std::string& name);

}  // namespace cdpr::sim
