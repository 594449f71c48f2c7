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

struct Options {
  int samples = 101;
  std::string csv_path;
  double weight_scale = 1.0;
  bool newton_only = false;
  cdpr::tension::BranchSearch branch = cdpr::tension::BranchSearch::kContinueFromStraightLine;
  int equilibrium_starts = 0;
};

// "" or the message naming the bad argument.
std::string ParseOptions(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; i += 2) {  // each option and its value
    const std::string arg = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    double x = 0;
    if (arg == "--samples" && v != nullptr && ParsePositive(v, &x) && x >= 2 && x == std::floor(x)) {
      o->samples = int(x);
    } else if (arg == "--csv" && v != nullptr) {
      o->csv_path = v;
    } else if (arg == "--weight-scale" && v != nullptr && ParsePositive(v, &x)) {
      o->weight_scale = x;
    } else if (arg == "--method" && v != nullptr && (std::string(v) == "b" || std::string(v) == "c")) {
      o->newton_only = std::string(v) == "c";
    } else if (arg == "--equilibria" && v != nullptr && ParsePositive(v, &x) && x == std::floor(x) && x <= 100000) {
      o->equilibrium_starts = int(x);
    } else if (arg == "--branch" && v != nullptr && (std::string(v) == "main" || std::string(v) == "direct")) {
      o->branch = std::string(v) == "main" ? cdpr::tension::BranchSearch::kContinueFromStraightLine
                                           : cdpr::tension::BranchSearch::kDirect;
    } else {
      return "bad argument '" + arg + (v ? std::string(" ") + v : std::string()) + "'";
    }
  }
  return "";
}

// The line's end points: the robot file's "trajectory" start and end. false with `error`.
bool ReadLine(const std::string& path, cdpr::robot::Vector3* start, cdpr::robot::Vector3* end, std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) {
    *error = "cannot read " + path;
    return false;
  }
  std::string text;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) text.append(buffer, n);
  std::fclose(f);
  double line[6];
  const std::size_t s = text.find("\"start\""), e = text.find("\"end\"");
  const std::size_t s_open = s == std::string::npos ? s : text.find('[', s);
  const std::size_t e_open = e == std::string::npos ? e : text.find('[', e);
  if (s_open == std::string::npos || e_open == std::string::npos || !ParseTriple(text.c_str() + s_open, &line[0]) ||
      !ParseTriple(text.c_str() + e_open, &line[3])) {
    *error = path + ": trajectory.start / trajectory.end not found";
    return false;
  }
  *start = cdpr::robot::Vector3(line[0], line[1], line[2]);
  *end = cdpr::robot::Vector3(line[3], line[4], line[5]);
  return true;
}

constexpr int kMaxEquilibria = 8;

// What the summary reports, accumulated over the samples.
struct LineStats {
  // Per method (b), (c): direct runs converged, and on which branch.
  struct DirectCount {
    int converged = 0, main = 0, secondary = 0, unchecked = 0;
  } direct[2];
  int sagging_samples = 0, sagging_max = 0;
  int samples_with_equilibria[kMaxEquilibria + 1] = {};  // index: number of distinct equilibria found
  // The cables' chords and weights, and sum_i w L_i / (2 m g): the weight the cables hang on the platform
  // (half of each) against the payload's, the first-order reading of the mean epsilon.
  double chord_min = INFINITY, chord_max = 0, sum_half_weight_ratio = 0;
  double max_ratio = 0, max_epsilon = 0, max_omega = 0, sum_epsilon = 0;
  int counted = 0, failures = 0, used_newton = 0;
};

// Each method run once from its straight-line start, whatever equilibrium it reaches; and, if asked, the
// number of distinct equilibria from `equilibrium_starts` starts.
void CountDirectRuns(const cdpr::tension::TensionProblem& problem, int equilibrium_starts, LineStats* st) {
  cdpr::tension::IterationOptions options;
  options.branch = cdpr::tension::BranchSearch::kDirect;
  for (int m = 0; m < 2; ++m) {
    cdpr::tension::Distribution d;
    if ((m == 0 ? cdpr::tension::DistributeLiuQiu(problem, options, &d)
                : cdpr::tension::DistributeNewton(problem, options, &d)) != cdpr::tension::Status::kOk) {
      continue;
    }
    ++st->direct[m].converged;
    if (d.branch == cdpr::tension::Branch::kContinuedFromStraightLine) ++st->direct[m].main;
    if (d.branch == cdpr::tension::Branch::kSecondary) ++st->direct[m].secondary;
    if (d.branch == cdpr::tension::Branch::kUnchecked) ++st->direct[m].unchecked;
  }
  if (equilibrium_starts > 0) {
    cdpr::tension::Distribution found[kMaxEquilibria];
    ++st->samples_with_equilibria[cdpr::tension::FindEquilibria(problem, cdpr::tension::IterationOptions{},
                                                                equilibrium_starts, found, kMaxEquilibria)];
  }
}

// Per cable: T^s, T^c, (9), (10), (11) into the statistics and the CSV row. false with `error` when the
// exact catenary cannot be solved.
bool CompareCables(const cdpr::robot::RobotModel& robot, const cdpr::tension::TensionProblem& problem, double w,
                   const cdpr::tension::Distribution& straight, const cdpr::tension::Distribution& hefty,
                   std::FILE* csv, LineStats* st, std::string* error) {
  for (int c = 0; c < robot.cable_count; ++c) {
    const auto& g = problem.cables[c];
    // The inextensible catenary at this H: the tension at both ends, (9) being the larger one.
    cdpr::catenary::CatenarySolution<double> sol;
    const cdpr::cable::CableProperties<double> cable{w, robot.cable.axial_stiffness_n};
    if (cdpr::catenary::SolveInverse<double>({g.span_m, g.height_m}, hefty.horizontal_force_n(c), cable, nullptr,
                                             &sol) != cdpr::catenary::Status::kOk) {
      *error = "exact catenary failed for cable " + std::to_string(c + 1);
      return false;
    }
    const double ts = straight.tension_b_n(c), tc = hefty.tension_b_n(c);
    const double tmax = std::max(sol.tension_a_n, sol.tension_b_n);
    const double epsilon = (tc - ts) / ts * 100;  // (10)
    const double omega = (tmax - tc) / tc * 100;  // (11)
    st->max_ratio = std::max(st->max_ratio, tc / ts);
    st->max_epsilon = std::max(st->max_epsilon, epsilon);
    st->max_omega = std::max(st->max_omega, omega);
    st->sum_epsilon += epsilon;
    ++st->counted;
    if (csv != nullptr) std::fprintf(csv, ",%.9g,%.9g,%.9g,%.9g,%.9g", ts, tc, tmax, epsilon, omega);
  }
  return true;
}

// One sample at s along the line. false with `error` when the run cannot go on; a sample without a
// solution is counted as a failure.
bool RunSample(const cdpr::robot::RobotModel& robot, const Options& o, double w, double s,
               const cdpr::robot::Vector3& p, std::FILE* csv, LineStats* st, std::string* error) {
  cdpr::tension::TensionProblem problem;
  if (cdpr::tension::MakeProblem(robot, cdpr::robot::Pose{p, cdpr::robot::Matrix3::Identity()}, robot.platform,
                                 &problem, error) != cdpr::tension::Status::kOk) {
    return false;
  }
  problem.weight_per_length_n_per_m = w;
  double half_weight_n = 0;
  for (int c = 0; c < robot.cable_count; ++c) {
    st->chord_min = std::min(st->chord_min, problem.cables[c].chord_m);
    st->chord_max = std::max(st->chord_max, problem.cables[c].chord_m);
    half_weight_n += 0.5 * w * problem.cables[c].chord_m;
  }
  st->sum_half_weight_ratio += half_weight_n / (robot.platform.mass_kg * robot.gravity_m_per_s2);
  cdpr::tension::Distribution straight, hefty;
  if (cdpr::tension::DistributeStraightLine(problem, &straight) != cdpr::tension::Status::kOk) {
    std::fprintf(stderr, "camera_robot_line: s = %.3f straight line: %s\n", s, straight.message.c_str());
    ++st->failures;
    return true;
  }
  CountDirectRuns(problem, o.equilibrium_starts, st);
  cdpr::tension::IterationOptions options;
  options.branch = o.branch;
  const char* method = "b";
  cdpr::tension::Status status = cdpr::tension::Status::kBadInput;
  if (!o.newton_only) status = cdpr::tension::DistributeLiuQiu(problem, options, &hefty);
  if (status != cdpr::tension::Status::kOk) {
    method = "c";
    ++st->used_newton;
    status = cdpr::tension::DistributeNewton(problem, options, &hefty);
  }
  if (status != cdpr::tension::Status::kOk) {
    std::fprintf(stderr, "camera_robot_line: s = %.3f catenary: %s\n", s, hefty.message.c_str());
    ++st->failures;
    return true;
  }
  if (csv != nullptr) std::fprintf(csv, "%.6f,%.9g,%.9g,%.9g,%s", s, p.x(), p.y(), p.z(), method);
  if (!CompareCables(robot, problem, w, straight, hefty, csv, st, error)) return false;
  st->sagging_samples += hefty.sagging_count > 0;
  st->sagging_max = std::max(st->sagging_max, hefty.sagging_count);
  if (csv != nullptr) {
    std::fprintf(csv, ",%s,", cdpr::tension::Name(hefty.branch));
    for (int j = 0; j < hefty.sagging_count; ++j) {
      std::fprintf(csv, "%s%d", j ? " " : "", hefty.sagging_cables[static_cast<std::size_t>(j)] + 1);
    }
    std::fprintf(csv, "\n");
  }
  return true;
}

void PrintSummary(const Options& o, double w, const LineStats& st) {
  std::printf(
      "{\"weight_scale\":%g,\"branch\":\"%s\",\"samples\":%d,\"failures\":%d,\"newton_samples\":%d,"
      "\"max_ratio_Tc_Ts\":%.6g,\"max_epsilon_percent\":%.6g,\"max_omega_percent\":%.6g,"
      "\"mean_epsilon_percent\":%.6g,\"cable_length_m\":[%.4g,%.4g],\"cable_weight_n\":[%.4g,%.4g],"
      "\"mean_half_cable_weight_over_payload_percent\":%.4g,"
      "\"sagging\":{\"samples\":%d,\"max_cables\":%d},\"direct\":{",
      o.weight_scale, o.branch == cdpr::tension::BranchSearch::kDirect ? "direct" : "main", o.samples, st.failures,
      st.used_newton, st.max_ratio, st.max_epsilon, st.max_omega, st.counted ? st.sum_epsilon / st.counted : 0.0,
      st.chord_min, st.chord_max, w * st.chord_min, w * st.chord_max, 100 * st.sum_half_weight_ratio / o.samples,
      st.sagging_samples, st.sagging_max);
  for (int m = 0; m < 2; ++m) {
    std::printf("%s\"%c\":{\"converged\":%d,\"main\":%d,\"secondary\":%d,\"unchecked\":%d}", m ? "," : "", "bc"[m],
                st.direct[m].converged, st.direct[m].main, st.direct[m].secondary, st.direct[m].unchecked);
  }
  std::printf("}");
  if (o.equilibrium_starts > 0) {
    std::printf(",\"equilibria\":{\"starts\":%d,\"samples_with_count\":[", o.equilibrium_starts);
    for (int n = 0; n <= kMaxEquilibria; ++n) std::printf("%s%d", n ? "," : "", st.samples_with_equilibria[n]);
    std::printf("]}");
  }
  std::printf("}\n");
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  const std::string bad = ParseOptions(argc, argv, &o);
  if (!bad.empty()) return Fail(bad);
  cdpr::robot::RobotModel robot;
  std::string error;
  const std::string path = cdpr::robot::SharedDataPath("camera_robot.json");
  if (cdpr::robot::LoadRobotModel(path, &robot, &error) != cdpr::robot::Status::kOk) return Fail(error);
  cdpr::robot::Vector3 start, end;
  if (!ReadLine(path, &start, &end, &error)) return Fail(error);
  const double w = robot.cable.weight_per_length_n_per_m * o.weight_scale;
  std::FILE* csv = o.csv_path.empty() ? nullptr : std::fopen(o.csv_path.c_str(), "w");
  if (!o.csv_path.empty() && csv == nullptr) return Fail("cannot write --csv '" + o.csv_path + "'");
  if (csv != nullptr) {
    std::fprintf(csv, "s,x,y,z,method");
    for (int c = 1; c <= robot.cable_count; ++c) {
      std::fprintf(csv, ",Ts%d,Tc%d,Tmax%d,epsilon%d,omega%d", c, c, c, c, c);
    }
    std::fprintf(csv, ",branch,sagging_cables\n");
  }
  LineStats st;
  for (int k = 0; k < o.samples; ++k) {
    const double s = double(k) / (o.samples - 1);
    const cdpr::robot::Vector3 p = start + s * (end - start);
    if (!RunSample(robot, o, w, s, p, csv, &st, &error)) return Fail(error);
  }
  if (csv != nullptr) std::fclose(csv);
  PrintSummary(o, w, st);
  return st.failures == 0 ? 0 : 1;
}
