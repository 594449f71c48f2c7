#include "sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "json_object.h"
#include "robot/robot_model.h"
#include "scenario_self_calibration.h"

namespace cdpr::sim {

bool FaultPlan::any() const {
  return bus.any() || kill_node > 0 || bus_off_node > 0 || coordinator_stop_ns != kNever || !sensors.empty() ||
         slack_node > 0 || overload_at_ns != kNever;
}

std::string BuiltInScenarioPath(const std::string& name) {
  const std::string path = std::string(CDPR_SIM_SCENARIO_DIR) + "/" + name + ".json";
  std::ifstream f(path);
  return f.good() ? path : std::string();
}

namespace {

// After "sensors": the estimator's noise defaults to the sensors' with the feedback frame's steps (protocol
// WinchFeedback: 0.1 N, 0.0002 rad) as uniform noise. CheckStiffnessCalibrationConfig states the estimator's
// ranges; here only that each is a finite number >= 0 (1e6 for the two counts).
bool StiffnessCalibration(const Object& top, Scenario* s, std::string* error) {
  coordinator::StiffnessCalibrationConfig& c = s->stiffness_calibration;
  c.estimator.tension_noise_n = std::hypot(s->sensors.tension.noise_stddev, 0.1 / std::sqrt(12.0));
  c.estimator.slope_noise_rad = std::hypot(s->sensors.slope.noise_stddev, 2e-4 / std::sqrt(12.0));
  const Json* cj = top.Get("stiffness_calibration");
  if (cj == nullptr) return true;
  if (!cj->is_object()) {
    *error = "scenario: 'stiffness_calibration' must be an object";
    return false;
  }
  const Object o(*cj, "scenario: stiffness_calibration: ",
                 {"duration_s", "ramp_s", "tension_noise_n", "slope_noise_rad", "min_samples", "max_stiffness_sigma",
                  "max_residual_rms", "stiffness_factor_min", "stiffness_factor_max", "max_iterations"});
  if (!o.RefuseUnknownKeys(error)) return false;
  const double big = std::numeric_limits<double>::infinity();
  double min_samples = c.estimator.min_samples, max_iterations = c.estimator.max_iterations;
  if (!Numbers(o,
               {{"duration_s", &c.duration_s, 0, big, false},
                {"ramp_s", &c.ramp_s, 0, big, false},
                {"tension_noise_n", &c.estimator.tension_noise_n, 0, big, false},
                {"slope_noise_rad", &c.estimator.slope_noise_rad, 0, big, false},
                {"min_samples", &min_samples, 0, 1e6, false},
                {"max_stiffness_sigma", &c.estimator.max_stiffness_sigma, 0, big, false},
                {"max_residual_rms", &c.estimator.max_residual_rms, 0, big, false},
                {"stiffness_factor_min", &c.estimator.stiffness_factor_min, 0, big, false},
                {"stiffness_factor_max", &c.estimator.stiffness_factor_max, 0, big, false},
                {"max_iterations", &max_iterations, 0, 1e6, false}},
               error)) {
    return false;
  }
  if (min_samples != std::floor(min_samples) || max_iterations != std::floor(max_iterations)) {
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

// Firmware parameters set for every winch: an object of parameter names and numbers (the names are checked
// against the firmware's table by ApplyWinchParameters).
bool ReadWinchParameters(const Object& top, Scenario* out, std::string* error) {
  const Json* wp = top.Get("winch_parameters");
  if (wp == nullptr) return true;
  if (!wp->is_object()) {
    *error = "scenario: 'winch_parameters' must be an object of firmware parameter names and numbers";
    return false;
  }
  for (auto it = wp->begin(); it != wp->end(); ++it) {
    if (!it.value().is_number()) {
      *error = "scenario: winch_parameters '" + it.key() + "' is not a number";
      return false;
    }
    out->winch_parameters.emplace_back(it.key(), it.value().get<double>());
  }
  return true;
}

// The motion: waypoints of Pc, a list of them in the robot file, or the user's pose CSV; exactly one.
bool ReadPath(const Object& top, const std::string& path, Scenario* out, std::string* error) {
  Scenario& s = *out;
  const char* const sources[] = {"waypoints_com_m", "waypoints_from_robot", "trajectory_csv"};
  std::vector<std::string> given;
  for (const char* k : sources) {
    if (top.Has(k)) given.emplace_back(k);
  }
  if (given.size() > 1) {
    *error = "scenario: '" + given[0] + "' and '" + given[1] + "' both give the path; give only one";
    return false;
  }
  // A self-calibration run makes its own path through the poses it chooses (sim/self_calibration_run.h).
  if (given.empty() && top.Has("self_calibration")) return true;
  if (given.empty()) {
    *error = "scenario: missing 'waypoints_com_m' (or 'waypoints_from_robot', 'trajectory_csv', 'self_calibration')";
    return false;
  }
  if (const Json* w = top.Get("waypoints_com_m")) return Points(*w, "waypoints_com_m", &s.waypoints_com_m, error);
  if (const Json* w = top.Get("waypoints_from_robot")) {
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
    const std::string key = w->get<std::string>();
    if (!rj.contains(key)) {
      *error = "scenario: robot file has no '" + key + "'";
      return false;
    }
    return Points(rj.at(key), key, &s.waypoints_com_m, error);
  }
  // The user's time-stamped poses (coordinator/pose_csv.h), relative to the scenario file's folder.
  std::string csv = top.Get("trajectory_csv")->get<std::string>();
  if (!csv.empty() && csv.front() != '/') {
    const std::size_t slash = path.rfind('/');
    if (slash != std::string::npos) csv = path.substr(0, slash + 1) + csv;
  }
  if (!coordinator::LoadPoseCsv(csv, &s.poses, error)) {
    *error = "scenario: trajectory_csv: " + *error;
    return false;
  }
  s.trajectory_csv = csv;
  return true;
}

// The plant's cables and the platform's damping, by name (sim/plant_cables.h).
bool ReadPlantCables(const Object& top, Scenario* s, std::string* error) {
  if (const Json* c = top.Get("plant_cables");
      c != nullptr && !ParsePlantCables(c->get<std::string>(), &s->plant_cables)) {
    *error = "scenario: 'plant_cables' = '" + c->get<std::string>() + "', expected quasi-static or lumped";
    return false;
  }
  if (const Json* d = top.Get("platform_damping")) {
    PlatformDamping damping{};
    if (!ParsePlatformDamping(d->get<std::string>(), &damping)) {
      *error = "scenario: 'platform_damping' = '" + d->get<std::string>() + "', expected linear or air";
      return false;
    }
    s->platform_damping = damping;
  }
  if (std::string bad = PlantCablesRefusal(*s); !bad.empty()) {
    *error = "scenario: " + bad;
    return false;
  }
  return true;
}

// The cable model, the feedback the winches use and the platform model, by name.
bool ReadModelChoices(const Object& top, Scenario* out, std::string* error) {
  Scenario& s = *out;
  if (const Json* m = top.Get("model");
      m != nullptr && !coordinator::ParseLengthModel(m->get<std::string>(), &s.model)) {
    *error = "scenario: 'model' = '" + m->get<std::string>() + "', expected massless, elastic, 1, 2 or 3";
    return false;
  }
  if (const Json* f = top.Get("feedback")) {
    const std::string fb = f->get<std::string>();
    if (fb == "planned") s.feedback = winch::FeedbackUse::kPlannedTension;
    else if (fb == "measured") s.feedback = winch::FeedbackUse::kMeasuredTension;
    else if (fb == "blend") s.feedback = winch::FeedbackUse::kBlend;
    else {
      *error = "scenario: 'feedback' = '" + fb + "', expected planned, measured or blend";
      return false;
    }
  }
  if (const Json* p = top.Get("platform")) {
    const std::string pl = p->get<std::string>();
    if (pl == "dynamic") s.platform = PlatformModel::kDynamic;
    else if (pl == "quasi-static") s.platform = PlatformModel::kQuasiStatic;
    else {
      *error = "scenario: 'platform' = '" + pl + "', expected dynamic or quasi-static";
      return false;
    }
  }
  return ReadPlantCables(top, out, error);
}

// The ranges of the top level's numbers, and why. Holds and dwells are bounded by max_duration_s through the
// run's whole duration (CheckRunDuration), so here only >= 0.
bool ReadNumbers(const Object& o, Scenario* out, std::string* error) {
  Scenario& s = *out;
  const double hold_max = std::numeric_limits<double>::infinity();
  return Numbers(
      o,
      {
          // Cable EA0: steel and fibre ropes of a few mm to a few cm are 1e5..1e8 N; 1e10 is a rigid bar.
          {"axial_stiffness_n", &s.axial_stiffness_n, 0, 1e10, true},
          // Platform + payload: the cables' tension_max of 8 winches carries tonnes at most.
          {"mass_kg", &s.mass_kg, 0, 1e4, true},
          {"carried_mass_kg", &s.carried_mass_kg, 0, 1e4, true},
          // Drag on a platform of tens to hundreds of kg: 1e5 N s/m is past critical damping of its stiffest
          // cable mode (2 sqrt(k m) ~ 5e4 N s/m for k ~ 1e6 N/m, 500 kg) and at the limit the 1 ms explicit
          // step of a 50 kg body can take (c dt / m < 2); beyond it the drag is no longer a damping model.
          {"linear_damping_n_s_per_m", &s.linear_damping_n_s_per_m, 0, 1e5, false},
          {"angular_damping_n_m_s", &s.angular_damping_n_m_s, 0, 1e5, false},
          // A model error of EA0: a factor of 10 either way is already no longer a calibration question.
          {"model_axial_stiffness_factor", &s.model_axial_stiffness_factor, 0.1, 10, false},
          // Winch drums and cables of CDPRs: the camera robot's 6 m/s is fast; 20 m/s, 100 m/s^2 beyond any.
          {"velocity_max_m_per_s", &s.limits.velocity_max_m_per_s, 0, 20, true},
          {"acceleration_max_m_per_s2", &s.limits.acceleration_max_m_per_s2, 0, 100, true},
          {"smoothing_s", &s.limits.smoothing_s, 0, 10, false},
          {"dwell_s", &s.dwell_s, 0, hold_max, false},
          {"start_hold_s", &s.start_hold_s, 0, hold_max, false},
          {"end_hold_s", &s.end_hold_s, 0, hold_max, false},
          // NullSpaceLengthCorrection (setpoint_planner.h) cancels `gain` of the winches' own correction in the
          // null space of W: 1 cancels all of it; above 1 it would drive the internal forces the other way.
          {"internal_force_gain", &s.internal_force_gain, 0, 1, false},
          // One mass step per sweep_step_s: shorter than 0.1 s (25 exchange cycles) no step settles.
          {"sweep_step_s", &s.sweep_step_s, 0.1, hold_max, false},
          // A simulated day: more is a mistake rather than a run (the run's wall time grows with it).
          {"max_duration_s", &s.max_duration_s, 0, 86400, true},
      },
      error);
}

bool ReadSensors(const Object& top, Scenario* s, std::string* error) {
  const Json* sj = top.Get("sensors");
  if (sj == nullptr) return true;
  if (!sj->is_object()) {
    *error = "scenario: 'sensors' must be an object";
    return false;
  }
  // Noise of the tension and slope sensors (plant.h's defaults otherwise): 1 kN and 0.1 rad are beyond any
  // sensor worth feeding back.
  const Object o(*sj, "scenario: sensors: ", {"tension_noise_n", "slope_noise_rad"});
  return o.RefuseUnknownKeys(error) && Numbers(o,
                                               {{"tension_noise_n", &s->sensors.tension.noise_stddev, 0, 1000, false},
                                                {"slope_noise_rad", &s->sensors.slope.noise_stddev, 0, 0.1, false}},
                                               error);
}

bool ReadScenario(std::string_view text, const std::string& path, Scenario* out, std::string* error) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const std::exception& e) {
    *error = "scenario: '" + path + "' is not JSON: " + e.what();
    return false;
  }
  if (!j.is_object()) {
    *error = "scenario: '" + path + "' is not a JSON object";
    return false;
  }
  // The top level's keys (docs/simulation.md lists them); "description" is prose for the reader.
  const Object top(j, "scenario: ",
                   {"name",
                    "description",
                    "robot",
                    "winch_from_robot",
                    "model_robot",
                    "axial_stiffness_n",
                    "winch_parameters",
                    "mass_kg",
                    "carried_mass_kg",
                    "linear_damping_n_s_per_m",
                    "angular_damping_n_m_s",
                    "model_axial_stiffness_factor",
                    "waypoints_com_m",
                    "waypoints_from_robot",
                    "trajectory_csv",
                    "velocity_max_m_per_s",
                    "acceleration_max_m_per_s2",
                    "smoothing_s",
                    "dwell_s",
                    "start_hold_s",
                    "end_hold_s",
                    "max_duration_s",
                    "internal_force_gain",
                    "sweep_step_s",
                    "mass_sweep_kg",
                    "plan_inertial_force",
                    "allow_unstable_feedback",
                    "gauge_cross_check",
                    "gauge_fallback",
                    "sensors",
                    "stiffness_calibration",
                    "self_calibration",
                    "model",
                    "feedback",
                    "platform",
                    "plant_cables",
                    "platform_damping",
                    "tolerances",
                    "tolerance_events",
                    "plant_errors"});
  if (!top.RefuseUnknownKeys(error)) return false;
  if (!top.RefuseNonStrings(
          {"name", "description", "robot", "winch_from_robot", "model_robot", "waypoints_from_robot", "trajectory_csv",
           "model", "feedback", "platform", "plant_cables", "platform_damping", "tolerances"},
          error)) {
    return false;
  }
  Scenario s;
  s.name = top.Has("name") ? top.Get("name")->get<std::string>() : path;
  if (const Json* d = top.Get("description")) (void)d->get<std::string>();
  if (const Json* r = top.Get("robot")) s.robot_file = r->get<std::string>();
  if (const Json* w = top.Get("winch_from_robot")) s.winch_robot_file = w->get<std::string>();
  if (const Json* m = top.Get("model_robot")) s.model_robot_file = m->get<std::string>();
  if (const Json* t = top.Get("tolerances")) s.tolerances_file = t->get<std::string>();
  if (!ReadWinchParameters(top, &s, error)) return false;
  if (!ReadNumbers(top, &s, error)) return false;
  if (!ReadPath(top, path, &s, error)) return false;
  for (auto [key, flag] : {std::pair<const char*, bool*>{"plan_inertial_force", &s.plan_inertial_force},
                           std::pair<const char*, bool*>{"allow_unstable_feedback", &s.allow_unstable_feedback},
                           std::pair<const char*, bool*>{"gauge_cross_check", &s.gauge_cross_check},
                           std::pair<const char*, bool*>{"gauge_fallback", &s.gauge_fallback},
                           std::pair<const char*, bool*>{"tolerance_events", &s.tolerance_events}}) {
    const Json* b = top.Get(key);
    if (b == nullptr) continue;
    if (!b->is_boolean()) {
      *error = std::string("scenario: '") + key + "' must be true or false";
      return false;
    }
    *flag = b->get<bool>();
  }
  if (!ReadSensors(top, &s, error)) return false;
  if (const Json* pe = top.Get("plant_errors")) {
    if (!ParsePlantErrors(pe->dump(), &s.plant_errors, error)) return false;
  }
  if (!StiffnessCalibration(top, &s, error)) return false;
  if (const Json* sc = top.Get("self_calibration")) {
    if (!ReadSelfCalibration(*sc, &s.self_calibration, error)) return false;
    if (top.Has("waypoints_com_m") || top.Has("waypoints_from_robot") || top.Has("trajectory_csv")) {
      *error =
          "scenario: 'self_calibration' makes its own path through the poses it chooses; give no "
          "'waypoints_com_m', 'waypoints_from_robot' or 'trajectory_csv' with it";
      return false;
    }
  }
  if (const Json* sweep = top.Get("mass_sweep_kg")) {
    if (!sweep->is_array()) {
      *error = "scenario: 'mass_sweep_kg' must be a list of masses";
      return false;
    }
    for (const Json& m : *sweep) {
      if (!m.is_number() || !(m.get<double>() > 0) || !(m.get<double>() <= 1e4)) {
        *error = "scenario: 'mass_sweep_kg' entries must be numbers in (0, 10000]";
        return false;
      }
      s.mass_sweep_kg.push_back(m.get<double>());
    }
  }
  if (!ReadModelChoices(top, &s, error)) return false;
  if (const std::string bad = CalibrationRefusal(s); !bad.empty()) {
    *error = "scenario: " + bad;
    return false;
  }
  *out = s;
  return true;
}

}  // namespace

std::string CalibrationRefusal(const Scenario& s) {
  if (s.feedback != winch::FeedbackUse::kPlannedTension || !(s.stiffness_calibration.duration_s > 0)) return "";
  return "'stiffness_calibration' needs measured or blend feedback: planned feedback uses no sensor, so it would "
         "calibrate nothing";
}

std::string ModelRobotRefusal(const Scenario& s, const robot::RobotModel& model) {
  if (s.model_robot_file.empty()) return "";
  if (s.self_calibration.enabled) {
    return "model_robot '" + s.model_robot_file +
           "' with self_calibration: a self-calibration starts from the robot file it corrects and compares "
           "with the truth built on it; give that file as 'robot'";
  }
  bool per_cable = false;
  for (int i = 0; i < model.cable_count; ++i) per_cable = per_cable || model.axial_stiffness_factor(i) != 1.0;
  if (per_cable && s.stiffness_calibration.duration_s > 0) {
    return "model_robot '" + s.model_robot_file +
           "' gives each cable its own EA0, which 'stiffness_calibration' (one EA0 for every cable) would "
           "overwrite: run it without (--no-stiffness-calibration)";
  }
  return "";
}

std::string CheckRunDuration(const Scenario& s, double duration_s) {
  if (duration_s <= s.max_duration_s) return "";
  // The part that makes it long, named by its key.
  const double sweep_s = s.sweep_step_s * static_cast<double>(s.mass_sweep_kg.size());
  const double dwells_s = s.poses.empty() && s.waypoints_com_m.size() > 2
                              ? s.dwell_s * static_cast<double>(s.waypoints_com_m.size() - 2)
                              : 0.0;
  const double motion_s = duration_s - s.start_hold_s - s.end_hold_s - sweep_s - dwells_s;
  const std::pair<double, std::string> parts[] = {
      {s.start_hold_s, "start_hold_s = " + Format(s.start_hold_s) + " s"},
      {s.end_hold_s, "end_hold_s = " + Format(s.end_hold_s) + " s"},
      {sweep_s, "mass_sweep_kg x sweep_step_s = " + Format(sweep_s) + " s"},
      {dwells_s, "dwell_s x the waypoints = " + Format(dwells_s) + " s"},
      {motion_s, s.poses.empty() ? "the motion (velocity_max_m_per_s = " + Format(s.limits.velocity_max_m_per_s) +
                                       ", acceleration_max_m_per_s2 = " + Format(s.limits.acceleration_max_m_per_s2) +
                                       ") = " + Format(motion_s) + " s"
                                 : "trajectory_csv's last row at t = " + Format(s.poses.back().time_s) + " s"}};
  const auto* longest = &parts[0];
  for (const auto& p : parts) {
    if (p.first > longest->first) longest = &p;
  }
  return "the run would last " + Format(duration_s) +
         " s of simulated time, more than max_duration_s = " + Format(s.max_duration_s) + " s (" + longest->second +
         "); raise max_duration_s (or --max-duration) if that is meant";
}

std::string CheckFaultTimes(const FaultPlan& f, double duration_s) {
  std::vector<std::pair<const char*, std::int64_t>> times = {{"--kill-winch", f.kill_at_ns},
                                                             {"--stop-coordinator", f.coordinator_stop_ns},
                                                             {"--slack", f.slack_at_ns},
                                                             {"--overload", f.overload_at_ns}};
  if (f.bus.burst_length_ns > 0) times.emplace_back("--burst", f.bus.burst_from_ns);
  if (f.bus_off_node > 0) times.emplace_back("--bus-off's end", f.bus_off_at_ns + f.bus_off_length_ns);
  if (f.kill_node > 0 && f.restart_after_ns >= 0 && f.kill_at_ns != kNever) {
    times.emplace_back("--kill-winch's restart", f.kill_at_ns + f.restart_after_ns);
  }
  for (const SensorFault& s : f.sensors) {
    const SensorFailure k = s.failure.kind;
    times.emplace_back(k == SensorFailure::kStuck          ? "--sensor-stuck"
                       : k == SensorFailure::kNotANumber   ? "--sensor-nan"
                       : k == SensorFailure::kNoisy        ? "--sensor-noisy"
                       : k == SensorFailure::kReportsFault ? "--sensor-fault"
                       : k == SensorFailure::kDrifting     ? "--sensor-drift"
                                                           : "a sensor fault",
                       s.failure.from_ns);
  }
  const double end_ns = duration_s * 1e9;
  for (const auto& [option, t_ns] : times) {
    if (t_ns == kNever || static_cast<double>(t_ns) < end_ns) continue;
    return std::string(option) + " at " + Format(static_cast<double>(t_ns) * 1e-9) +
           " s: at or after the run's end (the trajectory lasts " + Format(duration_s) + " s)";
  }
  return "";
}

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

std::string PlantCablesRefusal(const Scenario& s) {
  if (s.plant_cables == PlantCables::kLumped && s.platform != PlatformModel::kDynamic) {
    return "'plant_cables' lumped needs 'platform' dynamic: a quasi-static platform has no motion to give the "
           "cables' ends";
  }
  return "";
}

}  // namespace cdpr::sim
