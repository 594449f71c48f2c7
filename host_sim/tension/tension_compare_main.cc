// tension_compare: the three tension-distribution methods side by side, per pose, with the check of each.
//   tension_compare [--robot cogiro|cogiro12|camera_robot] [--mass KG] [--weight-scale S] [--inner variance|literal]
//                   [--position X,Y,Z]... [--line X,Y,Z X,Y,Z COUNT] [--trace N]
// Without positions: CoGiRo's table1_static_poses_com_m (210 kg); the camera robot's line of papers/001
// Section 4.1 at 11 points. Per pose: (a) centroid and minimum norm; (b) as the project runs it (the
// minimum-variance solution (8) under the bounds (7) inside the loop, continued from the straight-line
// solution); (b) as papers/001 prints it (steps 3-5 with the minimum-norm solution H = J^+ f, bounds ignored,
// once from the straight-line start, then step 6), with its first N steps ||H^(j) - H^(j-1)|| and min_i H_i^(j)
// (--trace, default 12); (c) with the objective --inner (default variance). Each (b)/(c) row names the
// branch it is on and the cables sagging below their attachment. Bad arguments: a message naming the value,
// exit code 2.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "robot/robot_model.h"
#include "tension/catenary_distribution.h"
#include "tension/check.h"
#include "tension/linearized_distribution.h"
#include "tension/position_list.h"

namespace {

using cdpr::robot::Vector3;
using namespace cdpr::tension;

int Usage(const std::string& why) {
  std::fprintf(stderr, "tension_compare: %s\n", why.c_str());
  return 2;
}

bool ParseDouble(const std::string& text, double* out) {
  char* end = nullptr;
  *out = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0';
}

bool ParseVector(const std::string& text, Vector3* out) {
  double v[3];
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = text.find(',', start);
    if ((i < 2) != (comma != std::string::npos)) return false;
    if (!ParseDouble(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start), &v[i])) {
      return false;
    }
    start = comma + 1;
  }
  *out = Vector3(v[0], v[1], v[2]);
  return true;
}

void PrintRow(const char* method, const Distribution& d, const DistributionCheck& own,
              const DistributionCheck* catenary, bool catenary_method) {
  std::printf("  %-24s %-16s iter %4d solves %4d  |F| %9.2e N  |M| %9.2e Nm  bound excess %9.3f N", method,
              Name(d.status), d.iterations, d.inner_solves, own.force_residual_n, own.moment_residual_n_m,
              own.largest_bound_excess_n);
  if (catenary != nullptr) {
    std::printf("  (catenary |F| %8.2e N |M| %8.2e Nm)", catenary->force_residual_n, catenary->moment_residual_n_m);
  }
  if (catenary_method && d.status == Status::kOk) {
    std::printf("  branch %s, sagging cables:", Name(d.branch));
    if (d.sagging_count == 0) std::printf(" none");
    for (int i = 0; i < d.sagging_count; ++i) std::printf(" %d", d.sagging_cables[static_cast<std::size_t>(i)] + 1);
  }
  std::printf("\n");
  if (!d.message.empty()) std::printf("    %s\n", d.message.c_str());
}

struct Options {
  std::string robot_name = "cogiro";
  double mass_kg = -1, weight_scale = 1;
  IterationOptions newton;  // (c)'s options (--inner)
  int trace_steps = 12;
  std::vector<Vector3> positions;
};

// "" or the message naming the bad argument.
std::string ParseOptions(int argc, char** argv, Options* o) {
  int i = 1;
  while (i < argc) {
    const std::string arg = argv[i];
    int values = 1;  // the option's values that follow it
    const auto value = [&](int ahead) -> std::string { return i + ahead < argc ? argv[i + ahead] : ""; };
    if (arg == "--robot") {
      o->robot_name = value(1);
    } else if (arg == "--mass") {
      if (!ParseDouble(value(1), &o->mass_kg) || !(o->mass_kg > 0)) return "--mass '" + value(1) + "': want kg > 0";
    } else if (arg == "--weight-scale") {
      if (!ParseDouble(value(1), &o->weight_scale) || !(o->weight_scale > 0)) {
        return "--weight-scale '" + value(1) + "': want a number > 0";
      }
    } else if (arg == "--inner") {
      if (value(1) == "variance") {
        o->newton.inner = InnerSolve::kMinimumVariance;
      } else if (value(1) == "literal") {
        o->newton.inner = InnerSolve::kMinimumNormThenOptimize;
      } else {
        return "--inner '" + value(1) + "': want variance or literal";
      }
    } else if (arg == "--trace") {
      double n = 0;
      if (!ParseDouble(value(1), &n) || n < 0 || n > IterationTrace::kCapacity || n != static_cast<int>(n)) {
        return "--trace '" + value(1) + "': want 0.." + std::to_string(IterationTrace::kCapacity);
      }
      o->trace_steps = static_cast<int>(n);
    } else if (arg == "--position") {
      Vector3 p;
      if (!ParseVector(value(1), &p)) return "--position '" + value(1) + "': want X,Y,Z";
      o->positions.push_back(p);
    } else if (arg == "--line") {
      Vector3 a, b;
      double count = 0;
      if (!ParseVector(value(1), &a)) return "--line start '" + value(1) + "': want X,Y,Z";
      if (!ParseVector(value(2), &b)) return "--line end '" + value(2) + "': want X,Y,Z";
      if (!ParseDouble(value(3), &count) || count < 2 || count > 10000) {
        return "--line count '" + value(3) + "': want 2..10000";
      }
      for (int k = 0; k < static_cast<int>(count); ++k) o->positions.push_back(a + (b - a) * k / (count - 1));
      values = 3;
    } else {
      return "unknown argument '" + arg + "'";
    }
    i += 1 + values;
  }
  return "";
}

// Every method at one pose, each row checked; the number of (b) and (c) runs that failed.
int CompareAt(const TensionProblem& problem, const Options& o) {
  int failures = 0;
  Distribution d;
  if (problem.cable_count - problem.dof <= 2) {
    (void)DistributeLinearized(problem, PolygonObjective::kCentroid, &d);  // d.status, which PrintRow prints
    const DistributionCheck own = CheckDistribution(problem, CableModel::kLinearized, d.horizontal_force_n);
    const DistributionCheck cat = CheckDistribution(problem, CableModel::kCatenary, d.horizontal_force_n);
    PrintRow("(a) polygon centroid", d, own, &cat, false);
    (void)DistributeLinearized(problem, PolygonObjective::kMinimumNorm, &d);  // d.status, which PrintRow prints
    PrintRow("(a) polygon min-norm", d, CheckDistribution(problem, CableModel::kLinearized, d.horizontal_force_n),
             nullptr, false);
  } else {  // the centroid is limited to m - n <= 2; the minimum-norm point is the QP of bounded_qp.h
    (void)DistributeLinearized(problem, PolygonObjective::kMinimumNorm, &d);  // d.status, which PrintRow prints
    PrintRow("(a) QP min-norm", d, CheckDistribution(problem, CableModel::kLinearized, d.horizontal_force_n), nullptr,
             false);
  }
  (void)DistributeLiuQiu(problem, IterationOptions{}, &d);  // d.status, which PrintRow prints
  PrintRow("(b) Liu & Qiu, project", d, CheckDistribution(problem, CableModel::kCatenary, d.horizontal_force_n),
           nullptr, true);
  failures += d.status != Status::kOk;
  IterationOptions literal;
  literal.inner = InnerSolve::kMinimumNormThenOptimize;
  literal.branch = BranchSearch::kDirect;
  IterationTrace trace;
  literal.trace = &trace;
  (void)DistributeLiuQiu(problem, literal, &d);  // d.status, which PrintRow prints
  PrintRow("(b) Liu & Qiu, as printed", d, CheckDistribution(problem, CableModel::kCatenary, d.horizontal_force_n),
           nullptr, true);
  if (o.trace_steps > 0) {
    std::printf("    as printed, j: ||H(j) - H(j-1)|| N / min H(j) N:");
    for (int j = 0; j < std::min({trace.count, o.trace_steps, IterationTrace::kCapacity}); ++j) {
      std::printf(" %d: %.3g / %.4g", j + 1, trace.step_n[static_cast<std::size_t>(j)],
                  trace.smallest_horizontal_force_n[static_cast<std::size_t>(j)]);
    }
    std::printf("%s\n", trace.count > o.trace_steps ? " ..." : "");
  }
  (void)DistributeNewton(problem, o.newton, &d);  // d.status, which PrintRow prints
  PrintRow("(c) Newton", d, CheckDistribution(problem, CableModel::kCatenary, d.horizontal_force_n), nullptr, true);
  failures += d.status != Status::kOk;
  return failures;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  const std::string bad = ParseOptions(argc, argv, &o);
  if (!bad.empty()) return Usage(bad);
  const std::string& robot_name = o.robot_name;
  // cogiro12: CoGiRo with four added cables (m - n = 6), at CoGiRo's poses and mass.
  const bool cogiro_frame = robot_name == "cogiro" || robot_name == "cogiro12";
  if (!cogiro_frame && robot_name != "camera_robot") {
    return Usage("--robot '" + robot_name + "': want cogiro, cogiro12 or camera_robot");
  }
  cdpr::robot::RobotModel robot;
  std::string error;
  const std::string path = cdpr::robot::SharedDataPath(robot_name + ".json");
  if (cdpr::robot::LoadRobotModel(path, &robot, &error) != cdpr::robot::Status::kOk) {
    std::fprintf(stderr, "tension_compare: %s: %s\n", path.c_str(), error.c_str());
    return 1;
  }
  const double mass_kg = o.mass_kg >= 0 ? o.mass_kg : cogiro_frame ? 210.0 : robot.platform.mass_kg;
  std::vector<Vector3>& positions = o.positions;
  if (positions.empty()) {
    if (cogiro_frame) {
      if (!ReadPositionList(path, "table1_static_poses_com_m", &positions, &error)) {
        std::fprintf(stderr, "tension_compare: %s\n", error.c_str());
        return 1;
      }
    } else {
      const Vector3 a(25, 25, 5), b(65, 53, 18);  // papers/001 Section 4.1
      for (int k = 0; k <= 10; ++k) positions.push_back(a + (b - a) * k / 10.0);
    }
  }
  std::printf("%s, %g kg, w = %g N/m (x%g), bounds [%g, %g] N, inner solve of (c) %s\n", robot.name.c_str(), mass_kg,
              robot.cable.weight_per_length_n_per_m * o.weight_scale, o.weight_scale, robot.cable.tension_min_n,
              robot.cable.tension_max_n, o.newton.inner == InnerSolve::kMinimumVariance ? "min-variance" : "literal");
  std::printf(
      "(b) project: min-variance (8) under (7) in the loop, continued from the straight line; "
      "(b) paper: min-norm J^+ f in steps 3-5 as printed, then step 6; (c) inner solve as above\n");
  int failures = 0;
  for (const Vector3& position : positions) {
    TensionProblem problem;
    if (ProblemAtCenterOfMass(robot, position, mass_kg, &problem, &error) != Status::kOk) {
      std::printf("Pc = (%g, %g, %g): %s\n", position.x(), position.y(), position.z(), error.c_str());
      ++failures;
      continue;
    }
    problem.weight_per_length_n_per_m *= o.weight_scale;
    std::printf("Pc = (%g, %g, %g)\n", position.x(), position.y(), position.z());
    failures += CompareAt(problem, o);
  }
  return failures == 0 ? 0 : 1;
}
