// camera_robot_line: papers/001 Section 4 reproduced. Along the camera robot's straight line (camera_robot.json
// "trajectory"), the tension at B of each cable with the straight-line model (T^s) and with the inextensible
// catenary (T^c), the maximum tension along each cable (9), and the relative differences epsilon (10) and
// omega (11). Both distributions use the minimum-variance objective (8) under the bounds (7) of the paper.
//
//   camera_robot_line [--samples N] [--csv FILE] [--weight-scale S] [--method b|c] [--branch main|direct]
//                     [--equilibria STARTS]
// The catenary distribution is (b), Liu & Qiu's iteration, by default; (c), the Newton solve, on request or
// when (b) fails (the summary says which). --branch main (default): the equilibrium continued from the
// straight-line solution (tension/catenary_distribution.h, BranchSearch); --branch direct: each method run
// once from its straight-line start, whatever equilibrium it reaches (the figures then mix branches).
// Either way the summary's "direct" says, per method, at how many samples the direct run converged and on
// which branch (main, secondary, unchecked), and "sagging" how many cables of the reported distributions
// hang below their attachment (lowest point strictly between the ends); cable_length_m / cable_weight_n the
// range of the chords and of w x chord over the line, and mean_half_cable_weight_over_payload_percent the mean
// of sum_i w L_i / (2 m g). --equilibria STARTS: at every sample, tension::FindEquilibria from STARTS starts;
// the summary's "equilibria" gives the largest number found at one sample and how many samples had 2, 3, ...
// Exit 2 on bad arguments, 1 if some sample has no solution.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cable/catenary.h"
#include "catenary/catenary.h"
#include "robot/pose.h"
#include "robot/robot_model.h"
#include "tension/catenary_distribution.h"
#include "tension/problem.h"

namespace {

int Fail(const std::string& message) {
  std::fprintf(stderr, "camera_robot_line: %s\n", message.c_str());
  return 2;
}

bool ParsePositive(const char* text, double* out) {
  char* end = nullptr;
  *out = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(*out) && *out > 0;
}

// "[x, y, z]" at s: three finite numbers (strtod says where a number ends, unlike sscanf).
bool ParseTriple(const char* s, double* v) {
  if (*s != '[') return false;
  ++s;
  for (int k = 0; k < 3; ++k) {
    char* end = nullptr;
    v[k] = std::strtod(s, &end);
    if (end == s || !std::isfinite(v[k])) return false;
    s = end;
    while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r') ++s;
    if (*s != (k < 2 ? ',' : ']')) return false;
    ++s;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  int samples = 101;
  std::string csv_path;
  double weight_scale = 1.0;
  bool newton_only = false;
  cdpr::tension::BranchSearch branch = cdpr::tension::BranchSearch::kContinueFromStraightLine;
  int equilibrium_starts = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    double x = 0;
    if (arg == "--samples" && v != nullptr && ParsePositive(v, &x) && x >= 2 && x == std::floor(x)) {
      samples = int(x);
    } else if (arg == "--csv" && v != nullptr) {
      csv_path = v;
    } else if (arg == "--weight-scale" && v != nullptr && ParsePositive(v, &x)) {
      weight_scale = x;
    } else if (arg == "--method" && v != nullptr && (std::string(v) == "b" || std::string(v) == "c")) {
      newton_only = std::string(v) == "c";
    } else if (arg == "--equilibria" && v != nullptr && ParsePositive(v, &x) && x == std::floor(x) && x <= 100000) {
      equilibrium_starts = int(x);
    } else if (arg == "--branch" && v != nullptr && (std::string(v) == "main" || std::string(v) == "direct")) {
      branch = std::string(v) == "main" ? cdpr::tension::BranchSearch::kContinueFromStraightLine
                                        : cdpr::tension::BranchSearch::kDirect;
    } else {
      return Fail("bad argument '" + arg + (v ? std::string(" ") + v : std::string()) + "'");
    }
    ++i;
  }
  cdpr::robot::RobotModel robot;
  std::string error;
  const std::string path = cdpr::robot::SharedDataPath("camera_robot.json");
  if (cdpr::robot::LoadRobotModel(path, &robot, &error) != cdpr::robot::Status::kOk) return Fail(error);
  // The line's end points are the file's "trajectory" start and end.
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) return Fail("cannot read " + path);
  std::string text;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) text.append(buffer, n);
  std::fclose(f);
  double line[6];
  {
    const std::size_t s = text.find("\"start\""), e = text.find("\"end\"");
    const std::size_t s_open = s == std::string::npos ? s : text.find('[', s);
    const std::size_t e_open = e == std::string::npos ? e : text.find('[', e);
    if (s_open == std::string::npos || e_open == std::string::npos || !ParseTriple(text.c_str() + s_open, &line[0]) ||
        !ParseTriple(text.c_str() + e_open, &line[3])) {
      return Fail(path + ": trajectory.start / trajectory.end not found");
    }
  }
  const cdpr::robot::Vector3 start(line[0], line[1], line[2]), end(line[3], line[4], line[5]);
  const double w = robot.cable.weight_per_length_n_per_m * weight_scale;
  std::FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  if (!csv_path.empty() && csv == nullptr) return Fail("cannot write --csv '" + csv_path + "'");
  if (csv != nullptr) {
    std::fprintf(csv, "s,x,y,z,method");
    for (int c = 1; c <= robot.cable_count; ++c) {
      std::fprintf(csv, ",Ts%d,Tc%d,Tmax%d,epsilon%d,omega%d", c, c, c, c, c);
    }
    std::fprintf(csv, ",branch,sagging_cables\n");
  }
  // Per method (b), (c): direct runs converged, and on which branch.
  struct DirectCount {
    int converged = 0, main = 0, secondary = 0, unchecked = 0;
  } direct[2];
  int sagging_samples = 0, sagging_max = 0;
  constexpr int kMaxEquilibria = 8;
  int samples_with_equilibria[kMaxEquilibria + 1] = {};  // index: number of distinct equilibria found
  // The cables' chords and weights, and sum_i w L_i / (2 m g): the weight the cables hang on the platform
  // (half of each) against the payload's, the first-order reading of the mean epsilon.
  double chord_min = INFINITY, chord_max = 0, sum_half_weight_ratio = 0;
  double max_ratio = 0, max_epsilon = 0, max_omega = 0, sum_epsilon = 0;
  int counted = 0, failures = 0, used_newton = 0;
  for (int k = 0; k < samples; ++k) {
    const double s = double(k) / (samples - 1);
    const cdpr::robot::Vector3 p = start + s * (end - start);
    cdpr::tension::TensionProblem problem;
    if (cdpr::tension::MakeProblem(robot, cdpr::robot::Pose{p, cdpr::robot::Matrix3::Identity()}, robot.platform,
                                   &problem, &error) != cdpr::tension::Status::kOk) {
      return Fail(error);
    }
    problem.weight_per_length_n_per_m = w;
    double half_weight_n = 0;
    for (int c = 0; c < robot.cable_count; ++c) {
      chord_min = std::min(chord_min, problem.cables[c].chord_m);
      chord_max = std::max(chord_max, problem.cables[c].chord_m);
      half_weight_n += 0.5 * w * problem.cables[c].chord_m;
    }
    sum_half_weight_ratio += half_weight_n / (robot.platform.mass_kg * robot.gravity_m_per_s2);
    cdpr::tension::Distribution straight, hefty;
    if (cdpr::tension::DistributeStraightLine(problem, &straight) != cdpr::tension::Status::kOk) {
      std::fprintf(stderr, "camera_robot_line: s = %.3f straight line: %s\n", s, straight.message.c_str());
      ++failures;
      continue;
    }
    cdpr::tension::IterationOptions options;
    options.branch = cdpr::tension::BranchSearch::kDirect;
    for (int m = 0; m < 2; ++m) {
      cdpr::tension::Distribution d;
      if ((m == 0 ? cdpr::tension::DistributeLiuQiu(problem, options, &d)
                  : cdpr::tension::DistributeNewton(problem, options, &d)) != cdpr::tension::Status::kOk) {
        continue;
      }
      ++direct[m].converged;
      if (d.branch == cdpr::tension::Branch::kContinuedFromStraightLine) ++direct[m].main;
      if (d.branch == cdpr::tension::Branch::kSecondary) ++direct[m].secondary;
      if (d.branch == cdpr::tension::Branch::kUnchecked) ++direct[m].unchecked;
    }
    if (equilibrium_starts > 0) {
      cdpr::tension::Distribution found[kMaxEquilibria];
      ++samples_with_equilibria[cdpr::tension::FindEquilibria(problem, cdpr::tension::IterationOptions{},
                                                              equilibrium_starts, found, kMaxEquilibria)];
    }
    options.branch = branch;
    const char* method = "b";
    cdpr::tension::Status st = cdpr::tension::Status::kBadInput;
    if (!newton_only) st = cdpr::tension::DistributeLiuQiu(problem, options, &hefty);
    if (st != cdpr::tension::Status::kOk) {
      method = "c";
      ++used_newton;
      st = cdpr::tension::DistributeNewton(problem, options, &hefty);
    }
    if (st != cdpr::tension::Status::kOk) {
      std::fprintf(stderr, "camera_robot_line: s = %.3f catenary: %s\n", s, hefty.message.c_str());
      ++failures;
      continue;
    }
    if (csv != nullptr) std::fprintf(csv, "%.6f,%.9g,%.9g,%.9g,%s", s, p.x(), p.y(), p.z(), method);
    for (int c = 0; c < robot.cable_count; ++c) {
      const auto& g = problem.cables[c];
      // The inextensible catenary at this H: the tension at both ends, (9) being the larger one.
      cdpr::catenary::CatenarySolution<double> sol;
      const cdpr::cable::CableProperties<double> cable{w, robot.cable.axial_stiffness_n};
      if (cdpr::catenary::SolveInverse<double>({g.span_m, g.height_m}, hefty.horizontal_force_n(c), cable, nullptr,
                                               &sol) != cdpr::catenary::Status::kOk) {
        return Fail("exact catenary failed for cable " + std::to_string(c + 1));
      }
      const double ts = straight.tension_b_n(c), tc = hefty.tension_b_n(c);
      const double tmax = std::max(sol.tension_a_n, sol.tension_b_n);
      const double epsilon = (tc - ts) / ts * 100;   // (10)
      const double omega = (tmax - tc) / tc * 100;   // (11)
      max_ratio = std::max(max_ratio, tc / ts);
      max_epsilon = std::max(max_epsilon, epsilon);
      max_omega = std::max(max_omega, omega);
      sum_epsilon += epsilon;
      ++counted;
      if (csv != nullptr) std::fprintf(csv, ",%.9g,%.9g,%.9g,%.9g,%.9g", ts, tc, tmax, epsilon, omega);
    }
    sagging_samples += hefty.sagging_count > 0;
    sagging_max = std::max(sagging_max, hefty.sagging_count);
    if (csv != nullptr) {
      std::fprintf(csv, ",%s,", cdpr::tension::BranchName(hefty.branch));
      for (int j = 0; j < hefty.sagging_count; ++j) {
        std::fprintf(csv, "%s%d", j ? " " : "", hefty.sagging_cables[static_cast<std::size_t>(j)] + 1);
      }
      std::fprintf(csv, "\n");
    }
  }
  if (csv != nullptr) std::fclose(csv);
  std::printf("{\"weight_scale\":%g,\"branch\":\"%s\",\"samples\":%d,\"failures\":%d,\"newton_samples\":%d,"
              "\"max_ratio_Tc_Ts\":%.6g,\"max_epsilon_percent\":%.6g,\"max_omega_percent\":%.6g,"
              "\"mean_epsilon_percent\":%.6g,\"cable_length_m\":[%.4g,%.4g],\"cable_weight_n\":[%.4g,%.4g],"
              "\"mean_half_cable_weight_over_payload_percent\":%.4g,"
              "\"sagging\":{\"samples\":%d,\"max_cables\":%d},\"direct\":{",
              weight_scale, branch == cdpr::tension::BranchSearch::kDirect ? "direct" : "main", samples, failures,
              used_newton, max_ratio, max_epsilon, max_omega, counted ? sum_epsilon / counted : 0.0, chord_min,
              chord_max, w * chord_min, w * chord_max, 100 * sum_half_weight_ratio / samples, sagging_samples,
              sagging_max);
  for (int m = 0; m < 2; ++m) {
    std::printf("%s\"%c\":{\"converged\":%d,\"main\":%d,\"secondary\":%d,\"unchecked\":%d}", m ? "," : "",
                "bc"[m], direct[m].converged, direct[m].main, direct[m].secondary, direct[m].unchecked);
  }
  std::printf("}");
  if (equilibrium_starts > 0) {
    std::printf(",\"equilibria\":{\"starts\":%d,\"samples_with_count\":[", equilibrium_starts);
    for (int n = 0; n <= kMaxEquilibria; ++n) std::printf("%s%d", n ? "," : "", samples_with_equilibria[n]);
    std::printf("]}");
  }
  std::printf("}\n");
  return failures == 0 ? 0 : 1;
}
