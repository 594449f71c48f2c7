// Feasibility of a whole trajectory before it is played: at every pose row and every `step_s` between, the
// planner must find a pose (IK), a tension distribution within the cable's bounds and valid cable models, and
// Pc's speed and acceleration must be within the limits. A user's trajectory that fails anywhere is refused
// with every failing sample named, rather than stopping the robot half-way.
#pragma once

#include <string>
#include <vector>

#include "coordinator/setpoint_planner.h"
#include "coordinator/trajectory.h"

namespace cdpr::coordinator {

struct TrajectoryProblem {
  double time_s = 0;  // on the trajectory's clock (holds included)
  int line = 0;       // the pose row that starts the interval (pose trajectories), 0 for waypoints
  std::string what;
};

// `plan_inertia`: plan for m a + weight (the dynamic platform), as the run will.
std::vector<TrajectoryProblem> CheckTrajectory(const Trajectory& trajectory, const SetpointPlanner& planner,
                                               const ProfileLimits& limits, double step_s, bool plan_inertia);

// "N infeasible samples: line L (t = T s): WHAT; ..." with at most `max_listed` of them.
std::string DescribeProblems(const std::vector<TrajectoryProblem>& problems, std::size_t max_listed);

}  // namespace cdpr::coordinator
