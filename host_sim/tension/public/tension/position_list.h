// Lists of platform positions stored in the robot JSON files beside the geometry (cogiro.json's
// table1_static_poses_com_m), for the tests, the benchmark and the CLI. robot::LoadRobotModel reads the
// geometry; this reads only the named list.
#pragma once

#include <string>
#include <vector>

#include "robot/types.h"

namespace cdpr::tension {

// false with `error` naming the key or entry at fault.
bool ReadPositionList(const std::string& json_path, const std::string& key, std::vector<robot::Vector3>* out,
                      std::string* error);

}  // namespace cdpr::tension

#include "robot/robot_model.h"
#include "tension/problem.h"

namespace cdpr::tension {

// The problem of carrying `mass_kg` with its centre of mass at `center_of_mass_world_m`, orientation
// identity, the centre of mass at the robot's platform centre of mass (the assumption of tension/problem.h).
Status ProblemAtCenterOfMass(const robot::RobotModel& robot, const robot::Vector3& center_of_mass_world_m,
                             double mass_kg, TensionProblem* out, std::string* error);

}  // namespace cdpr::tension
