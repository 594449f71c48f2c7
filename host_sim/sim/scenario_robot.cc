#include "sim/scenario_robot.h"

#include <cmath>
#include <string_view>
#include <vector>

namespace cdpr::sim {
namespace {

std::string RobotPath(const std::string& file) {
  return file.find('/') == std::string::npos ? robot::SharedDataPath(file) : file;
}

bool LoadRobotFor(const Scenario& scenario, const std::string& file, robot::RobotModel* out, std::string* error) {
  robot::RobotModel robot;
  if (robot::LoadRobotModel(RobotPath(file), &robot, error) != robot::Status::kOk) return false;
  if (scenario.axial_stiffness_n > 0) robot.cable.axial_stiffness_n = scenario.axial_stiffness_n;
  if (!scenario.winch_robot_file.empty()) {
    robot::RobotModel donor;
    if (robot::LoadRobotModel(RobotPath(scenario.winch_robot_file), &donor, error) != robot::Status::kOk) {
      *error = "winch_from_robot: " + *error;
      return false;
    }
    if (!donor.winch.present) {
      *error = "winch_from_robot '" + scenario.winch_robot_file + "' has no 'winch' data";
      return false;
    }
    robot.winch = donor.winch;
  }
  if (!(std::isfinite(robot.cable.axial_stiffness_n) && robot.cable.axial_stiffness_n > 0)) {
    *error = "robot '" + robot.name + "': cable EA0 = " + std::to_string(robot.cable.axial_stiffness_n) +
             "; the firmware's model (31) and the elastic plant need a finite stiffness: give the scenario "
             "'axial_stiffness_n'";
    return false;
  }
  if (!robot.winch.present) {
    *error = "robot '" + robot.name +
             "' has no winch data (drum radius, inertia): give the scenario "
             "'winch_from_robot'";
    return false;
  }
  if (robot.cable_count < robot.dof() || robot.cable_count > kMaxWinches) {
    *error = "robot '" + robot.name + "': " + std::to_string(robot.cable_count) + " cables; the simulator runs " +
             std::to_string(robot.dof()) + ".." + std::to_string(kMaxWinches) + " winches";
    return false;
  }
  *out = robot;
  return true;
}

}  // namespace

bool LoadScenarioRobot(const Scenario& scenario, robot::RobotModel* out, std::string* error) {
  return LoadRobotFor(scenario, scenario.robot_file, out, error);
}

bool LoadModelRobot(const Scenario& scenario, const robot::RobotModel& file_robot, robot::RobotModel* out,
                    std::string* error) {
  if (scenario.model_robot_file.empty()) {
    *out = file_robot;
    return true;
  }
  robot::RobotModel model;
  if (!LoadRobotFor(scenario, scenario.model_robot_file, &model, error)) {
    *error = "model_robot: " + *error;
    return false;
  }
  if (model.cable_count != file_robot.cable_count || model.point_mass != file_robot.point_mass) {
    *error = "model_robot '" + scenario.model_robot_file + "' has " + std::to_string(model.cable_count) + " cables" +
             (model.point_mass ? " on a point mass" : "") + ", the robot '" + scenario.robot_file + "' " +
             std::to_string(file_robot.cable_count) + (file_robot.point_mass ? " on a point mass" : "") +
             ": a model must be of the robot it drives";
    return false;
  }
  *out = model;
  return true;
}

bool ApplyWinchParameters(const Scenario& scenario, winch::WinchConfig* config, std::string* error) {
  winch::WinchConfig c = *config;
  std::size_t count = 0;
  const winch::ParameterSpec* table = winch::ParameterTable(count);
  for (const auto& [name, value] : scenario.winch_parameters) {
    const winch::ParameterSpec* spec = nullptr;
    for (std::size_t k = 0; k < count; ++k) {
      if (name == protocol::Name(table[k].key)) spec = &table[k];
    }
    if (spec == nullptr) {
      std::vector<std::string_view> names;
      for (std::size_t k = 0; k < count; ++k) names.emplace_back(protocol::Name(table[k].key));
      *error = "scenario: winch_parameters '" + name + "' is not a firmware parameter (winch/config.h)" +
               DidYouMean(name, names);
      return false;
    }
    if (spec->key == protocol::ParameterKey::kNodeId || spec->key == protocol::ParameterKey::kExitPointXM ||
        spec->key == protocol::ParameterKey::kExitPointYM || spec->key == protocol::ParameterKey::kExitPointZM ||
        spec->key == protocol::ParameterKey::kLengthAtZeroCountM ||
        spec->key == protocol::ParameterKey::kTensionOffsetN ||
        spec->key == protocol::ParameterKey::kTensionGainError ||
        spec->key == protocol::ParameterKey::kSlopeOffsetRad) {
      *error = "scenario: winch_parameters '" + name +
               "' differs per winch; the simulator sets it from the robot (a model_robot's calibration)";
      return false;
    }
    const float v = static_cast<float>(value);
    const protocol::ParameterStatus s = winch::ValidateParameter(spec->key, v);
    if (s != protocol::ParameterStatus::kOk) {
      *error = "scenario: winch_parameters '" + name + "' = " + std::to_string(value) + ": " + protocol::Name(s);
      return false;
    }
    (void)winch::WriteField(c, *spec, v);  // validated above: a typed field takes it
  }
  protocol::ParameterKey bad = protocol::ParameterKey::kNone;
  if (winch::ValidateConfig(c, bad) != protocol::ParameterStatus::kOk) {
    *error = std::string("winch configuration inconsistent at '") + protocol::Name(bad) +
             "' (set it in the scenario's winch_parameters)";
    return false;
  }
  *config = c;
  return true;
}

}  // namespace cdpr::sim
