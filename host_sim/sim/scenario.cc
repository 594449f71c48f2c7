#include "sim/scenario.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>
#include <utility>

#include "robot/robot_model.h"

namespace cdpr::sim {

bool FaultPlan::any() const {
  return bus.any() || kill_node > 0 || coordinator_stop_ns != kNever || !sensors.empty() || slack_node > 0 ||
         overload_at_ns != kNever;
}

std::string BuiltInScenarioPath(const std::string& name) {
  const std::string path = std::string(CDPR_SIM_SCENARIO_DIR) + "/" + name + ".json";
  std::ifstream f(path);
  return f.good() ? path : std::string();
}

namespace {

using Json = nlohmann::json;

bool Number(const Json& j, const char* key, double* out, std::string* error, bool positive = false) {
  if (!j.contains(key)) return true;  // optional: keep the default
  if (!j.at(key).is_number()) {
    *error = std::string("scenario: '") + key + "' is not a number";
    return false;
  }
  const double v = j.at(key).get<double>();
  if (!std::isfinite(v) || (positive && !(v > 0)) || v < 0) {
    *error =
        std::string("scenario: '") + key + "' = " + std::to_string(v) + (positive ? " must be > 0" : " must be >= 0");
    return false;
  }
  *out = v;
  return true;
}

// After "sensors": the estimator's noise defaults to the sensors' with the feedback frame's steps (protocol
// WinchFeedback: 0.1 N, 0.0002 rad) as uniform noise.
bool StiffnessCalibration(const Json& j, Scenario* s, std::string* error) {
  coordinator::StiffnessCalibrationConfig& c = s->stiffness_calibration;
  c.estimator.tension_noise_n = std::hypot(s->sensors.tension.noise_stddev, 0.1 / std::sqrt(12.0));
  c.estimator.slope_noise_rad = std::hypot(s->sensors.slope.noise_stddev, 2e-4 / std::sqrt(12.0));
  if (!j.contains("stiffness_calibration")) return true;
  const Json& cj = j.at("stiffness_calibration");
  if (!cj.is_object()) {
    *error = "scenario: 'stiffness_calibration' must be an object";
    return false;
  }
  double min_samples = c.estimator.min_samples, max_iterations = c.estimator.max_iterations;
  const std::pair<const char*, double*> keys[] = {{"duration_s", &c.duration_s},
                                                  {"ramp_s", &c.ramp_s},
                                                  {"tension_noise_n", &c.estimator.tension_noise_n},
                                                  {"slope_noise_rad", &c.estimator.slope_noise_rad},
                                                  {"min_samples", &min_samples},
                                                  {"max_stiffness_sigma", &c.estimator.max_stiffness_sigma},
                                                  {"max_residual_rms", &c.estimator.max_residual_rms},
                                                  {"stiffness_factor_min", &c.estimator.stiffness_factor_min},
                                                  {"stiffness_factor_max", &c.estimator.stiffness_factor_max},
                                                  {"max_iterations", &max_iterations}};
  for (const auto& [key, out] : keys) {
    if (!Number(cj, key, out, error)) {
      *error = "scenario: stiffness_calibration: " + error->substr(std::string("scenario: ").size());
      return false;
    }
  }
  for (const auto& it : cj.items()) {
    bool known = false;
    for (const auto& [key, out] : keys) known = known || it.key() == key;
    if (!known) {
      *error = "scenario: stiffness_calibration: unknown key '" + it.key() + "'";
      return false;
    }
  }
  if (min_samples != std::floor(min_samples) || max_iterations != std::floor(max_iterations) || min_samples > 1e6 ||
      max_iterations > 1e6) {
    *error = "scenario: stiffness_calibration: min_samples and max_iterations must be whole numbers <= 1e6";
    return false;
  }
  c.estimator.min_samples = static_cast<int>(min_samples);
  c.estimator.max_iterations = static_cast<int>(max_iterations);
  const std::string bad = coordinator::CheckStiffnessCalibrationConfig(c);
  if (!bad.empty()) {
    *error = "scenario: " + bad;
    return false;
  }
  return true;
}

bool Points(const Json& j, const std::string& name, std::vector<robot::Vector3>* out, std::string* error) {
  if (!j.is_array() || j.empty()) {
    *error = "scenario: '" + name + "' must be a non-empty list of [x, y, z]";
    return false;
  }
  out->clear();
  for (const Json& p : j) {
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number()) {
      *error = "scenario: '" + name + "' has an entry that is not [x, y, z]";
      return false;
    }
    out->emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  return true;
}

}  // namespace

namespace {

// Firmware parameters set for every winch: an object of parameter names and numbers.
bool ReadWinchParameters(const Json& j, Scenario* out, std::string* error) {
  Scenario& s = *out;
  if (j.contains("winch_parameters")) {
    const Json& wp = j.at("winch_parameters");
    if (!wp.is_object()) {
      *error = "scenario: 'winch_parameters' must be an object of firmware parameter names and numbers";
      return false;
    }
    for (auto it = wp.begin(); it != wp.end(); ++it) {
      if (!it.value().is_number()) {
        *error = "scenario: winch_parameters '" + it.key() + "' is not a number";
        return false;
      }
      s.winch_parameters.emplace_back(it.key(), it.value().get<double>());
    }
  }
  return true;
}

// The motion: waypoints of Pc, a list of them in the robot file, or the user's pose CSV.
bool ReadPath(const Json& j, const std::string& path, Scenario* out, std::string* error) {
  Scenario& s = *out;
  if (j.contains("waypoints_com_m")) {
    if (!Points(j.at("waypoints_com_m"), "waypoints_com_m", &s.waypoints_com_m, error)) return false;
  } else if (j.contains("waypoints_from_robot")) {
    // A list of poses stored in the robot's own JSON (e.g. Table I's).
    const std::string robot_path =
        s.robot_file.find('/') == std::string::npos ? robot::SharedDataPath(s.robot_file) : s.robot_file;
    std::ifstream rf(robot_path);
    Json rj;
    try {
      rj = Json::parse(rf);
    } catch (const std::exception& e) {
      *error = "scenario: robot file '" + robot_path + "': " + e.what();
      return false;
    }
    const std::string key = j.at("waypoints_from_robot").get<std::string>();
    if (!rj.contains(key)) {
      *error = "scenario: robot file has no '" + key + "'";
      return false;
    }
    if (!Points(rj.at(key), key, &s.waypoints_com_m, error)) return false;
  } else if (j.contains("trajectory_csv")) {
    // The user's time-stamped poses (coordinator/pose_csv.h), relative to the scenario file's folder.
    std::string csv = j.at("trajectory_csv").get<std::string>();
    if (!csv.empty() && csv.front() != '/') {
      const std::size_t slash = path.rfind('/');
      if (slash != std::string::npos) csv = path.substr(0, slash + 1) + csv;
    }
    if (!coordinator::LoadPoseCsv(csv, &s.poses, error)) {
      *error = "scenario: trajectory_csv: " + *error;
      return false;
    }
    s.trajectory_csv = csv;
  } else {
    *error = "scenario: missing 'waypoints_com_m' (or 'waypoints_from_robot', 'trajectory_csv')";
    return false;
  }
  return true;
}

// The cable model, the feedback the winches use and the platform model, by name.
bool ReadModelChoices(const Json& j, Scenario* out, std::string* error) {
  Scenario& s = *out;
  if (j.contains("model") && !coordinator::ParseLengthModel(j.at("model").get<std::string>(), &s.model)) {
    *error = "scenario: 'model' = '" + j.at("model").get<std::string>() + "', expected massless, elastic, 1, 2 or 3";
    return false;
  }
  if (j.contains("feedback")) {
    const std::string fb = j.at("feedback").get<std::string>();
    if (fb == "planned") s.feedback = winch::FeedbackUse::kPlannedTension;
    else if (fb == "measured") s.feedback = winch::FeedbackUse::kMeasuredTension;
    else if (fb == "blend") s.feedback = winch::FeedbackUse::kBlend;
    else {
      *error = "scenario: 'feedback' = '" + fb + "', expected planned, measured or blend";
      return false;
    }
  }
  if (j.contains("platform")) {
    const std::string pl = j.at("platform").get<std::string>();
    if (pl == "dynamic") s.platform = PlatformModel::kDynamic;
    else if (pl == "quasi-static") s.platform = PlatformModel::kQuasiStatic;
    else {
      *error = "scenario: 'platform' = '" + pl + "', expected dynamic or quasi-static";
      return false;
    }
  }
  return true;
}

bool ReadScenario(std::string_view text, const std::string& path, Scenario* out, std::string* error) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const std::exception& e) {
    *error = "scenario: '" + path + "' is not JSON: " + e.what();
    return false;
  }
  Scenario s;
  s.name = j.value("name", path);
  s.robot_file = j.value("robot", s.robot_file);
  s.winch_robot_file = j.value("winch_from_robot", s.winch_robot_file);
  if (!Number(j, "axial_stiffness_n", &s.axial_stiffness_n, error, true)) return false;
  if (!ReadWinchParameters(j, &s, error)) return false;
  if (!Number(j, "mass_kg", &s.mass_kg, error, true)) return false;
  if (!Number(j, "carried_mass_kg", &s.carried_mass_kg, error, true)) return false;
  if (!Number(j, "linear_damping_n_s_per_m", &s.linear_damping_n_s_per_m, error)) return false;
  if (!Number(j, "angular_damping_n_m_s", &s.angular_damping_n_m_s, error)) return false;
  if (!Number(j, "model_axial_stiffness_factor", &s.model_axial_stiffness_factor, error, true)) return false;
  if (!ReadPath(j, path, &s, error)) return false;
  if (!Number(j, "velocity_max_m_per_s", &s.limits.velocity_max_m_per_s, error, true)) return false;
  if (!Number(j, "acceleration_max_m_per_s2", &s.limits.acceleration_max_m_per_s2, error, true)) return false;
  if (!Number(j, "smoothing_s", &s.limits.smoothing_s, error)) return false;
  if (!Number(j, "dwell_s", &s.dwell_s, error)) return false;
  if (!Number(j, "start_hold_s", &s.start_hold_s, error)) return false;
  if (!Number(j, "end_hold_s", &s.end_hold_s, error)) return false;
  if (!Number(j, "internal_force_gain", &s.internal_force_gain, error)) return false;
  if (!Number(j, "sweep_step_s", &s.sweep_step_s, error, true)) return false;
  for (auto [key, flag] : {std::pair<const char*, bool*>{"plan_inertial_force", &s.plan_inertial_force},
                           std::pair<const char*, bool*>{"allow_unstable_feedback", &s.allow_unstable_feedback}}) {
    if (!j.contains(key)) continue;
    if (!j.at(key).is_boolean()) {
      *error = std::string("scenario: '") + key + "' must be true or false";
      return false;
    }
    *flag = j.at(key).get<bool>();
  }
  if (j.contains("sensors")) {
    // Noise of the tension and slope sensors (plant.h's defaults otherwise).
    const Json& sj = j.at("sensors");
    if (!Number(sj, "tension_noise_n", &s.sensors.tension.noise_stddev, error)) return false;
    if (!Number(sj, "slope_noise_rad", &s.sensors.slope.noise_stddev, error)) return false;
  }
  if (!StiffnessCalibration(j, &s, error)) return false;
  if (j.contains("mass_sweep_kg")) {
    for (const Json& m : j.at("mass_sweep_kg")) {
      if (!m.is_number() || !(m.get<double>() > 0)) {
        *error = "scenario: 'mass_sweep_kg' entries must be numbers > 0";
        return false;
      }
      s.mass_sweep_kg.push_back(m.get<double>());
    }
  }
  if (!ReadModelChoices(j, &s, error)) return false;
  *out = s;
  return true;
}

}  // namespace

// nlohmann's typed reads (value(), get<std::string>()) throw type_error for a value of another JSON type, e.g.
// "name": 5 or a file that is just a number (found by tests/fuzz/scenario_fuzz.cc): a bad value like any other.
bool ParseScenario(std::string_view json_text, const std::string& source_name, Scenario* out, std::string* error) {
  try {
    return ReadScenario(json_text, source_name, out, error);
  } catch (const nlohmann::json::exception& e) {
    *error = "scenario: '" + source_name + "': a value of the wrong JSON type: " + e.what();
    return false;
  }
}

bool LoadScenario(const std::string& path, Scenario* out, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream text;
  if (!f.good() || !(text << f.rdbuf())) {
    *error = "scenario: cannot read '" + path + "'";
    return false;
  }
  return ParseScenario(text.str(), path, out, error);
}

}  // namespace cdpr::sim
