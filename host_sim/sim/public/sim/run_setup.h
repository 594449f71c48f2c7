// What every program that runs a scenario builds from it alike: the lockstep simulation (simulation.h) and the
// real-time pair (host_sim/realtime: cdpr_coordinator on one side of the bus, cdpr_robot_emulator on the
// other). The coordinator's side: the motion (trajectory and mass schedule), the setpoint stream's
// configuration and the whole-trajectory check, the CAN node's configuration. The robot's side: each winch's
// configuration and the plant's.
#pragma once

#include <string>
#include <vector>

#include "coordinator/coordinator_node.h"
#include "coordinator/gauge_residual_monitor.h"
#include "coordinator/setpoint_planner.h"
#include "coordinator/setpoint_stream.h"
#include "coordinator/trajectory.h"
#include "robot/robot_model.h"
#include "sim/plant.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "sim/tolerance_envelope.h"
#include "winch/config.h"

namespace cdpr::sim {

// The trajectory (waypoints or the user's poses) with the start and end holds, and the mass known along it.
struct Motion {
  coordinator::MassSchedule masses;
  coordinator::Trajectory trajectory;
  double end_hold_s = 0;  // the scenario's, plus the payload sweep's steps
};

bool BuildMotion(const Scenario& scenario, const robot::RobotModel& robot, Motion* out, std::string* error);

// The coordinator's gauge fallbacks as the summary records them (a run with any is degraded).
std::vector<GaugeFallbackRecord> GaugeFallbackRecordsOf(const coordinator::CoordinatorNode& node);

// The setpoint stream the coordinator runs for `scenario` with the winches' shared configuration.
coordinator::SetpointStreamConfig StreamConfigOf(const Scenario& scenario, const winch::WinchConfig& shared);

// The whole trajectory checked before anything moves (every 10 ms and every row: the frame's box, the winches'
// speed and acceleration, the profile limits, the planner), then the plan of its start pose. false with
// `error` naming the first problems.
bool CheckMotion(const Scenario& scenario, const Motion& motion, const winch::WinchConfig& shared,
                 const coordinator::SetpointStreamConfig& stream_config, coordinator::SetpointStream& stream,
                 coordinator::PosePlan* plan0, std::string* error);

// The coordinator's CAN node for `winch_count` winches at the scenario's exchange rate. The trajectory ends
// with settle_and_hold where the winches use the gauges and its end hold lasts kSettleRestTimeConstants of
// their estimator's time constant (1 / (2 pi feedback_bandwidth_hz) of `shared`): then the low-passed
// target each drum settles on is where the loop has converged (e^-4 of a step left). A shorter end hold ends
// on hold, the drums braking where they are: settling on a target that still lags would move the platform.
inline constexpr double kSettleRestTimeConstants = 4.0;
coordinator::CoordinatorConfig CoordinatorConfigOf(const Scenario& scenario, int winch_count,
                                                   const winch::WinchConfig& shared);
// The gauges' cross-check for the tolerances a machine has (`envelope`, the robot's; nullptr: the
// defaults of coordinator/gauge_residual_monitor.h), at the scenario's exchange rate. Where the coordinator's
// `model` is a calibrated file that states how well it knows a gauge quantity (its sigmas), what is left of
// that quantity's error is kCalibratedGaugeSigmas x its largest sigma, and the check tolerates that instead
// when it is less.
inline constexpr double kCalibratedGaugeSigmas = 5.0;
coordinator::GaugeResidualConfig GaugeResidualConfigOf(const Scenario& scenario, const ToleranceEnvelope* envelope,
                                                       const robot::RobotModel& model);

// Winch `i` (0-based, node i + 1) of the robot: its exit point, cable, drum and the scenario's model and rates,
// before the scenario's `winch_parameters` (ApplyWinchParameters). `length_at_zero_count_m`: the drum's.
winch::WinchConfig MakeWinchConfig(const robot::RobotModel& robot, int i, const Scenario& scenario,
                                   double length_at_zero_count_m);

// The plant's truth for `robot` (the robot file as the coordinator and winches see it): each cable's EA0
// factor of a tolerance sample, then the scenario's plant_errors. false with `error` naming a bad error.
bool PlantRobotOf(const Scenario& scenario, const robot::RobotModel& robot, robot::RobotModel* plant_robot,
                  std::string* error);

// The plant of `scenario`: `plant_robot` is the truth (its cables' stiffness), `robot` what is believed (its
// platform and drums); `mass_kg` everything the cables carry at the start.
PlantConfig PlantConfigOf(const Scenario& scenario, const robot::RobotModel& robot,
                          const robot::RobotModel& plant_robot, double mass_kg);

}  // namespace cdpr::sim
