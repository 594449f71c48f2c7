// What a scenario adds to its robot file before the firmware and the plant can use it: a cable stiffness and
// drum data the file does not have (the camera robot of papers/001: inextensible cables, no winch), and
// firmware parameters that differ from winch/config.h's CoGiRo defaults (cable lengths, speeds).
#pragma once

#include <string>

#include "robot/robot_model.h"
#include "sim/scenario.h"
#include "winch/config.h"

namespace cdpr::sim {

// Loads the scenario's robot, applies `axial_stiffness_n` and `winch_robot_file`, and checks what the
// simulator needs: finite EA0 > 0, drum data, at most 8 cables. false with `error` naming what is missing.
bool LoadScenarioRobot(const Scenario& scenario, robot::RobotModel* out, std::string* error);

// The robot the coordinator and the winches use: the scenario's `model_robot_file` loaded as LoadScenarioRobot
// loads the robot (the same EA0 and drum additions), else `file_robot` itself. A model of another robot (its
// cable count or point mass not `file_robot`'s) is refused naming both files.
bool LoadModelRobot(const Scenario& scenario, const robot::RobotModel& file_robot, robot::RobotModel* out,
                    std::string* error);

// Sets the scenario's `winch_parameters` in `config` and validates the whole configuration as the firmware
// will. false with `error` naming the parameter (unknown name, out of range, inconsistent with another).
bool ApplyWinchParameters(const Scenario& scenario, winch::WinchConfig* config, std::string* error);

}  // namespace cdpr::sim
