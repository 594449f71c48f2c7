#include "tension/position_list.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

namespace cdpr::tension {

bool ReadPositionList(const std::string& json_path, const std::string& key, std::vector<robot::Vector3>* out,
                      std::string* error) {
  std::ifstream file(json_path);
  if (!file) {
    *error = "cannot open " + json_path;
    return false;
  }
  const nlohmann::json j = nlohmann::json::parse(file, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    *error = json_path + " is not JSON";
    return false;
  }
  if (!j.contains(key) || !j.at(key).is_array()) {
    *error = "'" + key + "' missing or not an array in " + json_path;
    return false;
  }
  std::vector<robot::Vector3> list;
  for (std::size_t i = 0; i < j.at(key).size(); ++i) {
    const nlohmann::json& e = j.at(key)[i];
    if (!e.is_array() || e.size() != 3 || !e[0].is_number() || !e[1].is_number() || !e[2].is_number()) {
      *error = "'" + key + "[" + std::to_string(i) + "]' is not [x, y, z]";
      return false;
    }
    list.emplace_back(e[0].get<double>(), e[1].get<double>(), e[2].get<double>());
    if (!list.back().allFinite()) {
      *error = "'" + key + "[" + std::to_string(i) + "]' is not finite";
      return false;
    }
  }
  *out = list;
  return true;
}

}  // namespace cdpr::tension

namespace cdpr::tension {

Status ProblemAtCenterOfMass(const robot::RobotModel& robot, const robot::Vector3& center_of_mass_world_m,
                             double mass_kg, TensionProblem* out, std::string* error) {
  robot::MassProperties body = robot.platform;
  body.mass_kg = mass_kg;
  const robot::Pose pose =
      robot::PoseFromCenterOfMass(center_of_mass_world_m, robot::Matrix3::Identity(), body.center_of_mass_m);
  return MakeProblem(robot, pose, body, out, error);
}

}  // namespace cdpr::tension
