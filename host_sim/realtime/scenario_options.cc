#include "realtime/scenario_options.h"

#include <cmath>
#include <cstdlib>

#include "coordinator/pose_csv.h"
#include "sim/scenario_robot.h"

namespace cdpr::realtime {

int TakeScenarioOption(int argc, char** argv, int* i, ScenarioOptions* o, std::string* error) {
  const std::string a = argv[*i];
  if (a == "--winch-parameter") {
    const std::string v = *i + 1 < argc ? argv[++*i] : "";
    const std::size_t eq = v.find('=');
    char* end = nullptr;
    const double value = eq == std::string::npos ? NAN : std::strtod(v.c_str() + eq + 1, &end);
    if (eq == std::string::npos || eq == 0 || end == v.c_str() + eq + 1 || *end != 0 || !std::isfinite(value)) {
      *error = "--winch-parameter '" + v + "': expected NAME=VALUE (a winch/config.h parameter and a number)";
      return -1;
    }
    o->winch_parameters.emplace_back(v.substr(0, eq), value);
    return 1;
  }
  if (a == "--time-scale") {
    const std::string v = *i + 1 < argc ? argv[++*i] : "";
    char* end = nullptr;
    const double k = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != 0 || !(k >= 1.0 && k <= 100.0)) {
      *error = "--time-scale '" + v + "': expected 1..100 (wall seconds per second of the protocol)";
      return -1;
    }
    o->time_scale = k;
    return 1;
  }
  std::string* target = a == "--bus"          ? &o->bus
                        : a == "--scenario"   ? &o->scenario
                        : a == "--robot"      ? &o->robot_file
                        : a == "--trajectory" ? &o->trajectory_csv
                        : a == "--feedback"   ? &o->feedback
                        : a == "--model"      ? &o->model
                        : a == "--platform"   ? &o->platform
                                              : nullptr;
  if (target == nullptr) return 0;
  if (*i + 1 >= argc) {
    *error = a + ": missing value";
    return -1;
  }
  *target = argv[++*i];
  return 1;
}

namespace {

bool LoadScenarioOf(const ScenarioOptions& o, sim::Scenario* s, std::string* error) {
  std::string path = sim::BuiltInScenarioPath(o.scenario);
  if (path.empty()) path = o.scenario;
  if (!sim::LoadScenario(path, s, error)) {
    *error = "--scenario '" + o.scenario + "': not a built-in scenario, and as a file: " + *error;
    return false;
  }
  if (!o.robot_file.empty()) s->robot_file = o.robot_file;
  s->winch_parameters.insert(s->winch_parameters.end(), o.winch_parameters.begin(), o.winch_parameters.end());
  if (!o.trajectory_csv.empty()) {
    if (!coordinator::LoadPoseCsv(o.trajectory_csv, &s->poses, error)) {
      *error = "--trajectory '" + o.trajectory_csv + "': " + *error;
      return false;
    }
    s->trajectory_csv = o.trajectory_csv;
  }
  if (!o.model.empty() && !coordinator::ParseLengthModel(o.model, &s->model)) {
    *error = "--model '" + o.model + "': expected massless, elastic, 1, 2 or 3";
    return false;
  }
  if (!o.feedback.empty()) {
    if (o.feedback == "planned") s->feedback = winch::FeedbackUse::kPlannedTension;
    else if (o.feedback == "measured") s->feedback = winch::FeedbackUse::kMeasuredTension;
    else if (o.feedback == "blend") s->feedback = winch::FeedbackUse::kBlend;
    else {
      *error = "--feedback '" + o.feedback + "': expected planned, measured or blend";
      return false;
    }
  }
  if (!o.platform.empty()) {
    if (o.platform == "quasi-static") s->platform = sim::PlatformModel::kQuasiStatic;
    else if (o.platform == "dynamic") s->platform = sim::PlatformModel::kDynamic;
    else {
      *error = "--platform '" + o.platform + "': expected quasi-static or dynamic";
      return false;
    }
  }
  if (s->stiffness_calibration.duration_s > 0) {
    // The calibration samples the start hold in lockstep; the real-time pair runs uncalibrated.
    s->stiffness_calibration.duration_s = 0;
  }
  return true;
}

}  // namespace

bool RunPlan::WinchConfigOf(int i, double length_at_zero_count_m, winch::WinchConfig* out, std::string* error) const {
  *out = sim::MakeWinchConfig(robot, i, scenario, length_at_zero_count_m);
  return sim::ApplyWinchParameters(scenario, out, error);
}

bool MakeRunPlan(const ScenarioOptions& options, RunPlan* p, std::string* error) {
  if (!LoadScenarioOf(options, &p->scenario, error)) return false;
  const sim::Scenario& s = p->scenario;
  if (!sim::LoadScenarioRobot(s, &p->robot, error)) return false;
  if (!sim::ApplyWinchParameters(s, &p->shared_config, error)) return false;
  if (!sim::BuildMotion(s, p->robot, &p->motion, error)) return false;
  if (!sim::PlantRobotOf(s, p->robot, &p->plant_robot, error)) return false;
  p->robot.cable.axial_stiffness_n *= s.model_axial_stiffness_factor;
  p->unplanned_mass_kg = s.carried_mass_kg > 0 ? s.carried_mass_kg - s.mass_kg : 0.0;
  if (std::string bad = sim::CheckRunDuration(s, p->motion.trajectory.duration_s()); !bad.empty()) {
    *error = bad;
    return false;
  }
  p->stream_config = sim::StreamConfigOf(s, p->shared_config);
  p->stream =
      std::make_unique<coordinator::SetpointStream>(p->robot, p->motion.trajectory, p->motion.masses, p->stream_config);
  return sim::CheckMotion(s, p->motion, p->shared_config, p->stream_config, *p->stream, &p->plan0, error);
}

}  // namespace cdpr::realtime
