// Feasibility of a whole trajectory before it is played, waypoints and pose CSV alike: at every pose row and
// every `step_s` between, in this order,
//   - the frame's box: Pc must lie within the box the exit points span (x and y between their least and
//     largest, z at most the highest exit point), and above the floor z = 0 unless the robot file's base frame
//     is not on the ground (RobotModel::base_frame_on_ground); every attachment point B_i (in the world) within the
//     same x, y range and below the same ceiling. The floor is Pc's alone: CoGiRo's measured Table I poses put its
//     lower attachment points up to 6.4 cm below z = 0 (its base frame is on the ground only to that accuracy);
//   - every cable's speed and acceleration within the winch's limits (WinchLimits): d/dt and d2/dt2 of the
//     straight length |A_i - B_i| by central differences over `step_s` (the sag and stretch change the
//     winch's length target far more slowly than the geometry does);
//   - Pc's speed and acceleration within the scenario's profile limits;
//   - the planner finds a pose (IK), a tension distribution within the cable's bounds and valid cable models.
// A user's trajectory that fails anywhere is refused with the first failing sample of each kind of problem
// named (and its worst), rather than stopping the robot half-way (or driving it into the floor).
#pragma once

#include <string>
#include <vector>

#include "coordinator/setpoint_planner.h"
#include "coordinator/trajectory.h"

namespace cdpr::coordinator {

// What the winches can follow (winch::WinchConfig velocity_limit_m_per_s, acceleration_limit_m_per_s2);
// 0: not checked.
struct WinchLimits {
  double speed_max_m_per_s = 0;
  double acceleration_max_m_per_s2 = 0;
};

struct TrajectoryProblem {
  double time_s = 0;  // on the trajectory's clock (holds included)
  int line = 0;       // the pose row that starts the interval (pose trajectories), 0 for waypoints
  int leg = 0;        // waypoints: the move (from 1) from waypoint leg - 1 to waypoint leg (from 0); else 0
  int cable = 0;      // the cable (from 1) at fault, 0 for none
  std::string kind;   // "frame", "cable speed", "cable acceleration", "Pc speed", "Pc acceleration", "plan"
  std::string what;
  double excess = 0;  // how far past its limit, in the limit's unit (m, m/s, m/s^2); 0 for the planner's
};

// Where Pc (platform orientation `rotation`, centre of mass `center_of_mass_platform_m` in the platform
// frame) leaves the frame's box (the rule above): "" inside, else what is outside and by which face (and
// by how much in `excess_m`, if given).
std::string OutsideFrame(const robot::RobotModel& robot, const Vector3& center_of_mass_m, const Matrix3& rotation,
                         const Vector3& center_of_mass_platform_m, double* excess_m = nullptr);

// `plan_inertia`: plan for m a + weight (the dynamic platform), as the run will. Every failing sample, in time
// order, one problem each (the first check it fails).
std::vector<TrajectoryProblem> CheckTrajectory(const Trajectory& trajectory, const SetpointPlanner& planner,
                                               const ProfileLimits& limits, double step_s, bool plan_inertia,
                                               const WinchLimits& winch = {});

// "N infeasible samples: after line L (t = T s): WHAT; ..." (pose rows) or "N infeasible samples: t = T s (leg
// K: waypoint K-1 -> K): WHAT; ..." (waypoints), naming the first sample of each kind, at most `max_listed`
// kinds, each followed by "(worst WHERE: WHAT)" when a later sample of that kind exceeds its limit by more.
std::string DescribeProblems(const std::vector<TrajectoryProblem>& problems, std::size_t max_listed);

}  // namespace cdpr::coordinator
