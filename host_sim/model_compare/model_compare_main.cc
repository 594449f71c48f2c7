// model_compare: papers/000 Section VI from the command line. For each target position of the centre of mass,
// each cable model's lengths are sent to the plant (exact elastic catenaries) and the reached position is
// reported with dL (33), dX (34), nu_max (35), eta_max (36).
//
//   model_compare [--robot FILE] --mass KG [--model massless|elastic|r1|r2|r3|all]
//                 (--pose X,Y,Z ... | --table1 | --mass-sweep FROM:TO:STEP --pose X,Y,Z) [--json] [--csv FILE]
//                 [--tension-min N] [--tension-max N]   (bounds of the tension distribution; default: the JSON's)
//                 [--plant-ea-scale S]   (the plant's EA0 = S x the models' EA0; default 1)
//                 [--trajectory "X,Y,Z;X,Y,Z;..." --vmax M_PER_S --amax M_PER_S2 --smoothing S --sample-period S]
// --trajectory samples straight moves between the waypoints, timed with the smoothed trapezoidal velocity
// profile of the coordinator (papers/000 ref. [22]); each sample is one target, warm-started from the last.
// --json prints one object per model: {"model":..,"mass":..,"poses":[{"target":[x,y,z],"reached":[x,y,z],
// "dX_m":..,"dL_m":..,"nu_max":..,"nu_max_lower_bound":..,"eta_max":..}]}; nu_max_lower_bound is the smallest
// nu_max any distribution of the pose and mass can have (tension/nu_bound.h, the vertical balance), 0 where the
// bound does not apply. Bad arguments: a message naming the value, exit code 2.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "coordinator/trajectory.h"
#include "model_compare/model_comparison.h"
#include "robot/robot_model.h"
#include "tension/position_list.h"

namespace {

using cdpr::model_compare::CableModelKind;
using cdpr::robot::Vector3;

int Fail(const std::string& message) {
  std::fprintf(stderr, "model_compare: %s\n", message.c_str());
  return 2;
}

bool ParseNumber(const std::string& text, double* out) {
  char* end = nullptr;
  *out = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && std::isfinite(*out);
}

bool ParseTriple(const std::string& text, char separator, double v[3]) {
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t stop = i < 2 ? text.find(separator, start) : text.size();
    if (stop == std::string::npos || !ParseNumber(text.substr(start, stop - start), &v[i])) return false;
    start = stop + 1;
  }
  return true;
}

struct Row {
  double mass_kg;
  cdpr::model_compare::PoseComparison result;
};

void PrintJson(CableModelKind model, const std::vector<Row>& rows) {
  std::printf("{\"model\":\"%s\",\"mass\":", cdpr::model_compare::Name(model));
  if (rows.size() > 1 && rows.front().mass_kg != rows.back().mass_kg) {
    std::printf("[");
    for (std::size_t i = 0; i < rows.size(); ++i) std::printf("%s%.17g", i ? "," : "", rows[i].mass_kg);
    std::printf("]");
  } else {
    std::printf("%.17g", rows.empty() ? 0.0 : rows.front().mass_kg);
  }
  std::printf(",\"poses\":[");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i].result;
    std::printf(
        "%s{\"target\":[%.17g,%.17g,%.17g],\"reached\":[%.17g,%.17g,%.17g],\"dX_m\":%.17g,\"dL_m\":%.17g,"
        "\"nu_max\":%.17g,\"nu_max_lower_bound\":%.17g,\"eta_max\":%.17g}",
        i ? "," : "", r.target_com_m.x(), r.target_com_m.y(), r.target_com_m.z(), r.reached_com_m.x(),
        r.reached_com_m.y(), r.reached_com_m.z(), r.dx_m, r.dl_m, r.nu_max, r.nu_max_lower_bound, r.eta_max);
  }
  std::printf("]}\n");
}

struct Args {
  std::string robot_path = cdpr::robot::SharedDataPath("cogiro.json");
  double mass_kg = -1;
  std::vector<CableModelKind> models{std::begin(cdpr::model_compare::kAllModels),
                                     std::end(cdpr::model_compare::kAllModels)};
  std::vector<Vector3> targets;
  bool table1 = false, json = false;
  double sweep[3] = {0, 0, 0};
  bool have_sweep = false;
  std::string csv_path;
  double tension_min_n = -1, tension_max_n = -1;
  double plant_ea_scale = 1.0;
  std::string trajectory_text;
  cdpr::coordinator::ProfileLimits limits;
  double sample_period_s = 0.1;
};

std::string Given(const char* v) { return v ? v : ""; }

// An option that takes a number: "" or the message naming the bad value.
std::string ParseNumberOption(const std::string& arg, const char* v, Args* a) {
  double x = 0;
  if (arg == "--mass") {
    if (v == nullptr || !ParseNumber(v, &a->mass_kg) || !(a->mass_kg > 0)) {
      return "bad --mass '" + Given(v) + "' (expected kg > 0)";
    }
  } else if (arg == "--tension-min" || arg == "--tension-max") {
    if (v == nullptr || !ParseNumber(v, &x) || !(x > 0)) return "bad " + arg + " '" + Given(v) + "' (expected N > 0)";
    (arg == "--tension-min" ? a->tension_min_n : a->tension_max_n) = x;
  } else if (arg == "--plant-ea-scale") {
    if (v == nullptr || !ParseNumber(v, &a->plant_ea_scale) || !(a->plant_ea_scale > 0)) {
      return "bad --plant-ea-scale '" + Given(v) + "' (expected a number > 0)";
    }
  } else {  // --vmax, --amax, --smoothing, --sample-period
    if (v == nullptr || !ParseNumber(v, &x) || x < 0 || (x == 0 && arg != "--smoothing")) {
      return "bad " + arg + " '" + Given(v) + "' (expected a positive number)";
    }
    if (arg == "--vmax") a->limits.velocity_max_m_per_s = x;
    if (arg == "--amax") a->limits.acceleration_max_m_per_s2 = x;
    if (arg == "--smoothing") a->limits.smoothing_s = x;
    if (arg == "--sample-period") a->sample_period_s = x;
  }
  return "";
}

// "" or the message naming the bad argument.
std::string ParseArgs(int argc, char** argv, Args* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const char* v = nullptr;
    auto value = [&]() { return v = i + 1 < argc ? argv[++i] : nullptr; };
    if (arg == "--mass" || arg == "--tension-min" || arg == "--tension-max" || arg == "--plant-ea-scale" ||
        arg == "--vmax" || arg == "--amax" || arg == "--smoothing" || arg == "--sample-period") {
      std::string bad = ParseNumberOption(arg, value(), a);
      if (!bad.empty()) return bad;
    } else if (arg == "--robot" || arg == "--trajectory" || arg == "--csv") {
      if (value() == nullptr) {
        return arg == "--robot" ? "--robot needs a file"
               : arg == "--csv" ? "--csv needs a file"
                                : "--trajectory needs waypoints X,Y,Z;X,Y,Z;...";
      }
      (arg == "--robot" ? a->robot_path : arg == "--csv" ? a->csv_path : a->trajectory_text) = v;
    } else if (arg == "--model") {
      if (value() == nullptr) return "--model needs a name";
      if (std::string(v) != "all") {
        CableModelKind m;
        if (!cdpr::model_compare::ParseModel(v, &m)) {
          return std::string("bad --model '") + v + "' (expected massless, elastic, r1, r2, r3 or all)";
        }
        a->models.assign(1, m);
      }
    } else if (arg == "--pose") {
      double p[3];
      if (value() == nullptr || !ParseTriple(v, ',', p)) return "bad --pose '" + Given(v) + "' (expected X,Y,Z in m)";
      a->targets.emplace_back(p[0], p[1], p[2]);
    } else if (arg == "--mass-sweep") {
      double* sweep = a->sweep;
      if (value() == nullptr || !ParseTriple(v, ':', sweep) || !(sweep[0] > 0) || !(sweep[2] > 0) ||
          sweep[1] < sweep[0]) {
        return "bad --mass-sweep '" + Given(v) + "' (expected FROM:TO:STEP kg, 0 < FROM <= TO)";
      }
      a->have_sweep = true;
    } else if (arg == "--table1" || arg == "--json") {
      (arg == "--table1" ? a->table1 : a->json) = true;
    } else {
      return "unknown argument '" + arg + "'";
    }
  }
  return "";
}

// --trajectory's waypoints sampled every sample_period_s into the targets (and their times). false with
// `error` for a bad waypoint or trajectory.
bool SampleTrajectory(const Args& a, std::vector<Vector3>* targets, std::vector<double>* times_s, std::string* error) {
  std::vector<Vector3> waypoints;
  const std::string& text = a.trajectory_text;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t stop = std::min(text.find(';', start), text.size());
    double p[3];
    const std::string item = text.substr(start, stop - start);
    if (!ParseTriple(item, ',', p)) {
      *error = "bad --trajectory waypoint '" + item + "' (expected X,Y,Z)";
      return false;
    }
    waypoints.emplace_back(p[0], p[1], p[2]);
    start = stop + 1;
  }
  cdpr::coordinator::Trajectory trajectory;
  if (!trajectory.Build(waypoints, a.limits, 0.0, 0.0, 0.0, error)) {
    *error = "--trajectory: " + *error;
    return false;
  }
  for (int k = 0; k * a.sample_period_s <= trajectory.duration_s() + 1e-9; ++k) {
    const double t = k * a.sample_period_s;  // not accumulated: no drift, no float loop counter
    times_s->push_back(t);
    targets->push_back(trajectory.Sample(t).position_m);
  }
  return true;
}

void PrintTable(CableModelKind model, const std::vector<Row>& rows) {
  std::printf("model %-8s\n  %7s %-24s %-24s %9s %9s %7s %7s %8s\n", cdpr::model_compare::Name(model), "mass",
              "target (m)", "reached (m)", "dX (cm)", "dL (cm)", "nu_max", "eta_max", "nu_bound");
  for (const Row& row : rows) {
    const auto& r = row.result;
    std::printf("  %7.1f (%6.3f, %6.3f, %6.3f)  (%6.3f, %6.3f, %6.3f)  %9.3f %9.3f %7.4f %7.4f %8.4f\n", row.mass_kg,
                r.target_com_m.x(), r.target_com_m.y(), r.target_com_m.z(), r.reached_com_m.x(), r.reached_com_m.y(),
                r.reached_com_m.z(), 100 * r.dx_m, 100 * r.dl_m, r.nu_max, r.eta_max, r.nu_max_lower_bound);
  }
}

void WriteCsvRow(std::FILE* csv, CableModelKind model, double mass_kg, double time_s, const Vector3& target,
                 const cdpr::model_compare::PoseComparison& r) {
  std::fprintf(csv, "%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
               cdpr::model_compare::Name(model), mass_kg, time_s, target.x(), target.y(), target.z(),
               r.reached_com_m.x(), r.reached_com_m.y(), r.reached_com_m.z(), r.dx_m, r.dl_m, r.nu_max, r.eta_max,
               r.nu_max_lower_bound);
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  const std::string bad = ParseArgs(argc, argv, &a);
  if (!bad.empty()) return Fail(bad);
  if (a.mass_kg <= 0 && !a.have_sweep) return Fail("--mass KG is required (or --mass-sweep)");
  cdpr::robot::RobotModel robot;
  std::string error;
  if (cdpr::robot::LoadRobotModel(a.robot_path, &robot, &error) != cdpr::robot::Status::kOk) {
    return Fail("robot '" + a.robot_path + "': " + error);
  }
  if (a.tension_min_n > 0) robot.cable.tension_min_n = a.tension_min_n;
  if (a.tension_max_n > 0) robot.cable.tension_max_n = a.tension_max_n;
  if (!(robot.cable.tension_min_n < robot.cable.tension_max_n)) {
    return Fail("tension bounds [" + std::to_string(robot.cable.tension_min_n) + ", " +
                std::to_string(robot.cable.tension_max_n) + "] N are empty");
  }
  std::vector<Vector3>& targets = a.targets;
  if (a.table1 && !cdpr::tension::ReadPositionList(a.robot_path, "table1_static_poses_com_m", &targets, &error)) {
    return Fail("table1 poses: " + error);
  }
  std::vector<double> times_s;
  if (!a.trajectory_text.empty() && !SampleTrajectory(a, &targets, &times_s, &error)) return Fail(error);
  if (targets.empty()) return Fail("no target: give --pose X,Y,Z, --table1 or --trajectory");
  if (a.have_sweep && targets.size() != 1) return Fail("--mass-sweep takes exactly one --pose");

  std::vector<double> masses;
  if (a.have_sweep) {
    for (int k = 0; a.sweep[0] + k * a.sweep[2] <= a.sweep[1] + 1e-9; ++k)
      masses.push_back(a.sweep[0] + k * a.sweep[2]);
  } else {
    masses.push_back(a.mass_kg);
  }

  std::FILE* csv = nullptr;
  if (!a.csv_path.empty()) {
    csv = std::fopen(a.csv_path.c_str(), "w");
    if (csv == nullptr) return Fail("cannot write --csv '" + a.csv_path + "'");
    std::fprintf(csv,
                 "model,mass_kg,time_s,target_x,target_y,target_z,reached_x,reached_y,reached_z,dX_m,dL_m,nu_max,eta_"
                 "max,nu_max_lower_bound\n");
  }
  int failures = 0;
  for (CableModelKind model : a.models) {
    std::vector<Row> rows;
    for (double m : masses) {
      const cdpr::model_compare::ComparisonInput input{&robot, cdpr::model_compare::BodyWithMass(robot, m),
                                                       a.plant_ea_scale};
      cdpr::statics::Equilibrium warm;
      for (std::size_t k = 0; k < targets.size(); ++k) {
        const Vector3& target = targets[k];
        Row row{m, {}};
        if (!cdpr::model_compare::ComparePose(input, target, model, &warm, &row.result, &error)) {
          std::fprintf(stderr, "model_compare: %s at (%g, %g, %g), %g kg: %s\n", cdpr::model_compare::Name(model),
                       target.x(), target.y(), target.z(), m, error.c_str());
          ++failures;
          continue;
        }
        rows.push_back(row);
        if (csv != nullptr) WriteCsvRow(csv, model, m, k < times_s.size() ? times_s[k] : 0.0, target, row.result);
      }
    }
    if (a.json) {
      PrintJson(model, rows);
    } else {
      PrintTable(model, rows);
    }
  }
  if (csv != nullptr) std::fclose(csv);
  return failures == 0 ? 0 : 1;
}
