#include "calibration/robot_file.h"

#include <fstream>
#include <nlohmann/json.hpp>

namespace cdpr::calibration {

bool WriteCalibratedRobotFile(const std::string& source_path, const std::string& out_path,
                              const CalibrationParameters& p, std::string* error, const Identifiability* sigmas) {
  std::ifstream in(source_path);
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    *error = "cannot read the robot file '" + source_path + "' as a JSON object";
    return false;
  }
  nlohmann::ordered_json points = nlohmann::ordered_json::array(), factors = points, zeros = points;
  nlohmann::ordered_json offsets = points, gains = points, slopes = points;
  for (int i = 0; i < p.cable_count; ++i) {
    const CableCalibration& c = p.cable[static_cast<std::size_t>(i)];
    points.push_back({c.exit_point_m.x(), c.exit_point_m.y(), c.exit_point_m.z()});
    factors.push_back(c.axial_stiffness_factor);
    zeros.push_back(c.encoder_zero_m);
    offsets.push_back(c.tension_offset_n);
    gains.push_back(c.tension_gain_error);
    slopes.push_back(c.slope_offset_rad);
  }
  j["exit_points_A"] = points;
  j["cable_axial_stiffness_factor"] = factors;
  // The gauges' calibration as the fit has it (0 for what it did not solve: the readings then stand).
  j["calibration"] = {{"method", "self-calibration, elastic catenary (docs/calibration.md)"},
                      {"encoder_zero_m", zeros},
                      {"tension_offset_n", offsets},
                      {"tension_gain_error", gains},
                      {"slope_offset_rad", slopes},
                      {"note", "per-winch parameters: the encoder zeros and the gauges' calibration"}};
  if (sigmas != nullptr) {
    // Only what the fit solved for: a quantity it did not solve has sigma 0 on every cable.
    const auto put = [&](const char* key, const std::array<double, robot::kMaxCables>& sigma) {
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      bool solved = false;
      for (int i = 0; i < p.cable_count; ++i) {
        list.push_back(sigma[static_cast<std::size_t>(i)]);
        solved = solved || sigma[static_cast<std::size_t>(i)] > 0;
      }
      if (solved) j["calibration"][key] = list;
    };
    put("tension_offset_sigma_n", sigmas->tension_offset_sigma_n);
    put("tension_gain_sigma", sigmas->tension_gain_sigma);
    put("slope_offset_sigma_rad", sigmas->slope_offset_sigma_rad);
  }
  std::ofstream out(out_path);
  out << j.dump(2) << "\n";
  if (!out) {
    *error = "cannot write '" + out_path + "'";
    return false;
  }
  return true;
}

}  // namespace cdpr::calibration
