// The options cdpr_coordinator and cdpr_robot_emulator share: the bus, the scenario, and what replaces parts of
// it (the robot file, a pose CSV, the feedback mode, the length model, the platform model); and what both sides
// build from the scenario alike: the robot as the coordinator and the winches believe it, the winches' shared
// configuration, the motion and its start plan.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "coordinator/setpoint_planner.h"
#include "coordinator/setpoint_stream.h"
#include "robot/robot_model.h"
#include "sim/run_setup.h"
#include "sim/scenario.h"
#include "winch/config.h"

namespace cdpr::realtime {

inline constexpr const char* kDefaultBus = "udp:239.74.163.2:43113";

struct ScenarioOptions {
  std::string bus = kDefaultBus;
  std::string scenario = "cogiro-trajectory";
  std::string robot_file, trajectory_csv, feedback, model, platform;
  std::vector<std::pair<std::string, double>> winch_parameters;  // added to the scenario's
  double time_scale = 1.0;                                       // realtime/wall_clock.h's SetTimeScale
};

inline constexpr const char* kScenarioOptionsHelp =
    R"(  --bus URI              udp:[GROUP[:PORT]] (default udp:239.74.163.2:43113) | socketcan:IF (e.g. can0)
  --scenario NAME|FILE   a cdpr_sim scenario (default cogiro-trajectory; cdpr_sim --help lists them)
  --robot FILE           the robot file instead of the scenario's
  --trajectory CSV       time-stamped poses t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg instead of its waypoints
  --feedback F           planned | measured | blend (default: the scenario's)
  --model M              massless | elastic | 1 | 2 | 3 (default: the scenario's)
  --platform P           quasi-static | dynamic (default: the scenario's)
  --winch-parameter NAME=VALUE   a firmware parameter (winch/config.h) for every winch, after the scenario's
                         winch_parameters (the coordinator and the emulator must be given the same)
  --time-scale K         run K times slower than the wall clock (1..100, default 1: real time), for a
                         machine too slow for the 4 ms exchange (the test VM); both programs take the same K,
                         and every period, timeout and timing figure is in the protocol's time
)";

// argv[*i] when it is one of the options above: 1 taken (with its value; *i advanced), 0 not one of them,
// -1 its value is missing or bad (`error` says so).
int TakeScenarioOption(int argc, char** argv, int* i, ScenarioOptions* options, std::string* error);

// Everything both sides build from the options, checked as cdpr_sim checks it.
struct RunPlan {
  sim::Scenario scenario;
  robot::RobotModel robot;           // as the coordinator and the winches believe it
  robot::RobotModel plant_robot;     // the truth (the scenario's plant stiffness factors)
  winch::WinchConfig shared_config;  // the scenario's parameters for every winch
  sim::Motion motion;
  coordinator::SetpointStreamConfig stream_config;
  std::unique_ptr<coordinator::SetpointStream> stream;  // refers to motion: a RunPlan is not copied
  coordinator::PosePlan plan0;                          // the start pose, where the platform rests before the motion
  double unplanned_mass_kg = 0;                         // carried but not planned for (the scenario's carried_mass_kg)

  // Node i + 1's configuration (`length_at_zero_count_m`: its drum's), the scenario's parameters applied.
  bool WinchConfigOf(int i, double length_at_zero_count_m, winch::WinchConfig* out, std::string* error) const;
};

bool MakeRunPlan(const ScenarioOptions& options, RunPlan* out, std::string* error);

}  // namespace cdpr::realtime
