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

#include "model_compare/model_comparison.h"
#include "coordinator/trajectory.h"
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
  std::printf("{\"model\":\"%s\",\"mass\":", cdpr::model_compare::ModelName(model));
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
    std::printf("%s{\"target\":[%.17g,%.17g,%.17g],\"reached\":[%.17g,%.17g,%.17g],\"dX_m\":%.17g,\"dL_m\":%.17g,"
                "\"nu_max\":%.17g,\"nu_max_lower_bound\":%.17g,\"eta_max\":%.17g}",
                i ? "," : "", r.target_com_m.x(), r.target_com_m.y(), r.target_com_m.z(), r.reached_com_m.x(),
                r.reached_com_m.y(), r.reached_com_m.z(), r.dx_m, r.dl_m, r.nu_max, r.nu_max_lower_bound, r.eta_max);
  }
  std::printf("]}\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string robot_path = cdpr::robot::SharedDataPath("cogiro.json");
  double mass_kg = -1;
  std::vector<CableModelKind> models(std::begin(cdpr::model_compare::kAllModels),
                                     std::end(cdpr::model_compare::kAllModels));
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
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* what) -> const char* {
      if (i + 1 >= argc) return nullptr;
      (void)what;
      return argv[++i];
    };
    if (arg == "--robot") {
      const char* v = value("file");
      if (v == nullptr) return Fail("--robot needs a file");
      robot_path = v;
    } else if (arg == "--mass") {
      const char* v = value("kg");
      if (v == nullptr || !ParseNumber(v, &mass_kg) || !(mass_kg > 0)) {
        return Fail(std::string("bad --mass '") + (v ? v : "") + "' (expected kg > 0)");
      }
    } else if (arg == "--model") {
      const char* v = value("name");
      if (v == nullptr) return Fail("--model needs a name");
      if (std::string(v) != "all") {
        CableModelKind m;
        if (!cdpr::model_compare::ParseModel(v, &m)) {
          return Fail(std::string("bad --model '") + v + "' (expected massless, elastic, r1, r2, r3 or all)");
        }
        models.assign(1, m);
      }
    } else if (arg == "--pose") {
      const char* v = value("x,y,z");
      double p[3];
      if (v == nullptr || !ParseTriple(v, ',', p)) {
        return Fail(std::string("bad --pose '") + (v ? v : "") + "' (expected X,Y,Z in m)");
      }
      targets.emplace_back(p[0], p[1], p[2]);
    } else if (arg == "--table1") {
      table1 = true;
    } else if (arg == "--mass-sweep") {
      const char* v = value("from:to:step");
      if (v == nullptr || !ParseTriple(v, ':', sweep) || !(sweep[0] > 0) || !(sweep[2] > 0) ||
          sweep[1] < sweep[0]) {
        return Fail(std::string("bad --mass-sweep '") + (v ? v : "") + "' (expected FROM:TO:STEP kg, 0 < FROM <= TO)");
      }
      have_sweep = true;
    } else if (arg == "--tension-min" || arg == "--tension-max") {
      const char* v = value("N");
      double t = 0;
      if (v == nullptr || !ParseNumber(v, &t) || !(t > 0)) {
        return Fail("bad " + arg + " '" + (v ? v : "") + "' (expected N > 0)");
      }
      (arg == "--tension-min" ? tension_min_n : tension_max_n) = t;
    } else if (arg == "--plant-ea-scale") {
      const char* v = value("S");
      if (v == nullptr || !ParseNumber(v, &plant_ea_scale) || !(plant_ea_scale > 0)) {
        return Fail(std::string("bad --plant-ea-scale '") + (v ? v : "") + "' (expected a number > 0)");
      }
    } else if (arg == "--trajectory") {
      const char* v = value("waypoints");
      if (v == nullptr) return Fail("--trajectory needs waypoints X,Y,Z;X,Y,Z;...");
      trajectory_text = v;
    } else if (arg == "--vmax" || arg == "--amax" || arg == "--smoothing" || arg == "--sample-period") {
      const char* v = value("number");
      double x = 0;
      if (v == nullptr || !ParseNumber(v, &x) || x < 0 || (x == 0 && arg != "--smoothing")) {
        return Fail("bad " + arg + " '" + (v ? v : "") + "' (expected a positive number)");
      }
      if (arg == "--vmax") limits.velocity_max_m_per_s = x;
      if (arg == "--amax") limits.acceleration_max_m_per_s2 = x;
      if (arg == "--smoothing") limits.smoothing_s = x;
      if (arg == "--sample-period") sample_period_s = x;
    } else if (arg == "--json") {
      json = true;
    } else if (arg == "--csv") {
      const char* v = value("file");
      if (v == nullptr) return Fail("--csv needs a file");
      csv_path = v;
    } else {
      return Fail("unknown argument '" + arg + "'");
    }
  }
  if (mass_kg <= 0 && !have_sweep) return Fail("--mass KG is required (or --mass-sweep)");
  cdpr::robot::RobotModel robot;
  std::string error;
  if (cdpr::robot::LoadRobotModel(robot_path, &robot, &error) != cdpr::robot::Status::kOk) {
    return Fail("robot '" + robot_path + "': " + error);
  }
  if (tension_min_n > 0) robot.cable.tension_min_n = tension_min_n;
  if (tension_max_n > 0) robot.cable.tension_max_n = tension_max_n;
  if (!(robot.cable.tension_min_n < robot.cable.tension_max_n)) {
    return Fail("tension bounds [" + std::to_string(robot.cable.tension_min_n) + ", " +
                std::to_string(robot.cable.tension_max_n) + "] N are empty");
  }
  if (table1 && !cdpr::tension::ReadPositionList(robot_path, "table1_static_poses_com_m", &targets, &error)) {
    return Fail("table1 poses: " + error);
  }
  std::vector<double> times_s;
  if (!trajectory_text.empty()) {
    std::vector<Vector3> waypoints;
    std::size_t start = 0;
    while (start <= trajectory_text.size()) {
      const std::size_t stop = std::min(trajectory_text.find(';', start), trajectory_text.size());
      double p[3];
      const std::string item = trajectory_text.substr(start, stop - start);
      if (!ParseTriple(item, ',', p)) return Fail("bad --trajectory waypoint '" + item + "' (expected X,Y,Z)");
      waypoints.emplace_back(p[0], p[1], p[2]);
      start = stop + 1;
    }
    cdpr::coordinator::Trajectory trajectory;
    if (!trajectory.Build(waypoints, limits, 0.0, 0.0, 0.0, &error)) return Fail("--trajectory: " + error);
    for (int k = 0; k * sample_period_s <= trajectory.duration_s() + 1e-9; ++k) {
      const double t = k * sample_period_s;  // not accumulated: no drift, no float loop counter
      times_s.push_back(t);
      targets.push_back(trajectory.Sample(t).position_m);
    }
  }
  if (targets.empty()) return Fail("no target: give --pose X,Y,Z, --table1 or --trajectory");
  if (have_sweep && targets.size() != 1) return Fail("--mass-sweep takes exactly one --pose");

  std::vector<double> masses;
  if (have_sweep) {
    for (int k = 0; sweep[0] + k * sweep[2] <= sweep[1] + 1e-9; ++k) masses.push_back(sweep[0] + k * sweep[2]);
  } else {
    masses.push_back(mass_kg);
  }

  std::FILE* csv = nullptr;
  if (!csv_path.empty()) {
    csv = std::fopen(csv_path.c_str(), "w");
    if (csv == nullptr) return Fail("cannot write --csv '" + csv_path + "'");
    std::fprintf(csv, "model,mass_kg,time_s,target_x,target_y,target_z,reached_x,reached_y,reached_z,dX_m,dL_m,nu_max,eta_max,nu_max_lower_bound\n");
  }
  int failures = 0;
  for (CableModelKind model : models) {
    std::vector<Row> rows;
    for (double m : masses) {
      const cdpr::model_compare::ComparisonInput input{&robot, cdpr::model_compare::BodyWithMass(robot, m),
                                                       plant_ea_scale};
      cdpr::statics::Equilibrium warm;
      for (std::size_t k = 0; k < targets.size(); ++k) {
        const Vector3& target = targets[k];
        Row row{m, {}};
        if (!cdpr::model_compare::ComparePose(input, target, model, &warm, &row.result, &error)) {
          std::fprintf(stderr, "model_compare: %s at (%g, %g, %g), %g kg: %s\n", cdpr::model_compare::ModelName(model),
                       target.x(), target.y(), target.z(), m, error.c_str());
          ++failures;
          continue;
        }
        rows.push_back(row);
        if (csv != nullptr) {
          const auto& r = row.result;
          std::fprintf(csv, "%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                       cdpr::model_compare::ModelName(model), m, k < times_s.size() ? times_s[k] : 0.0, target.x(), target.y(), target.z(),
                       r.reached_com_m.x(), r.reached_com_m.y(), r.reached_com_m.z(), r.dx_m, r.dl_m, r.nu_max,
                       r.eta_max, r.nu_max_lower_bound);
        }
      }
    }
    if (json) {
      PrintJson(model, rows);
    } else {
      std::printf("model %-8s\n  %7s %-24s %-24s %9s %9s %7s %7s %8s\n", cdpr::model_compare::ModelName(model),
                  "mass", "target (m)", "reached (m)", "dX (cm)", "dL (cm)", "nu_max", "eta_max", "nu_bound");
      for (const Row& row : rows) {
        const auto& r = row.result;
        std::printf("  %7.1f (%6.3f, %6.3f, %6.3f)  (%6.3f, %6.3f, %6.3f)  %9.3f %9.3f %7.4f %7.4f %8.4f\n",
                    row.mass_kg, r.target_com_m.x(), r.target_com_m.y(), r.target_com_m.z(), r.reached_com_m.x(),
                    r.reached_com_m.y(), r.reached_com_m.z(), 100 * r.dx_m, 100 * r.dl_m, r.nu_max, r.eta_max,
                    r.nu_max_lower_bound);
      }
    }
  }
  if (csv != nullptr) std::fclose(csv);
  return failures == 0 ? 0 : 1;
}
