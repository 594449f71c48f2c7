// feedback_margin: the linearised closed loop's least damping ratio (sim/feedback_margin.h) over a
// scenario's poses (its waypoints and its trajectory sampled every --every s) and a list of carried masses.
//   feedback_margin [--scenario NAME|FILE] [--masses KG,KG,...] [--bandwidth HZ] [--share S] [--direct D]
//                   [--damping G] [--internal-force-gain G] [--every S] [--critical] [--tolerances [FILE]]
// --critical also prints, per pose and mass, the estimator bandwidth at which the least damping ratio
// crosses zero (bisection). --tolerances: at each pose and mass the least damping ratio over the corners of
// the robot's tolerance envelope (FILE, or the one beside the robot file: sim/robust_margin.h) and the worst
// corner. Prints one row per pose and mass, then the minimum over them.
// Exit: 0 every margin >= kMinFeedbackDampingRatio, 1 one below, 2 bad arguments.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "coordinator/setpoint_planner.h"
#include "coordinator/trajectory.h"
#include "sim/feedback_margin.h"
#include "sim/robust_margin.h"
#include "sim/scenario.h"
#include "sim/scenario_robot.h"
#include "sim/tolerance_envelope.h"

namespace {

using namespace cdpr;

int Usage(const std::string& message) {
  std::fprintf(stderr, "feedback_margin: %s\n", message.c_str());
  return 2;
}

// Usage() for a bad argument, as the result of ParseOptions.
bool Refuse(const std::string& message) {
  Usage(message);
  return false;
}

bool ParseList(const std::string& s, std::vector<double>* out) {
  std::stringstream in(s);
  std::string item;
  out->clear();
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != 0 || !std::isfinite(v) || v <= 0) return false;
    out->push_back(v);
  }
  return !out->empty();
}

struct Options {
  std::string scenario_name = "cogiro-trajectory";
  std::vector<double> masses;
  double bandwidth_hz = -1, share = -1, direct = -1, damping = -1, internal_force_gain = -1, every_s = 1.0;
  bool critical = false;
  bool tolerances = false;
  std::string tolerances_file;  // "": the robot's
};

// false after printing the usage for a bad argument.
bool ParseOptions(int argc, char** argv, Options* out) {
  Options& o = *out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    char* end = nullptr;
    if (a == "--scenario" && has_value) {
      o.scenario_name = argv[++i];
    } else if (a == "--masses" && has_value) {
      if (!ParseList(argv[++i], &o.masses)) return Refuse(std::string("bad --masses: ") + argv[i]);
    } else if (a == "--bandwidth" && has_value) {
      o.bandwidth_hz = std::strtod(argv[++i], &end);
      if (*end != 0 || !(o.bandwidth_hz > 0)) return Refuse(std::string("bad --bandwidth: ") + argv[i]);
    } else if (a == "--share" && has_value) {
      o.share = std::strtod(argv[++i], &end);
      if (*end != 0 || !(o.share >= 0 && o.share <= 1)) return Refuse(std::string("bad --share: ") + argv[i]);
    } else if (a == "--direct" && has_value) {
      o.direct = std::strtod(argv[++i], &end);
      if (*end != 0 || !(o.direct >= 0 && o.direct <= 1)) return Refuse(std::string("bad --direct: ") + argv[i]);
    } else if (a == "--damping" && has_value) {
      o.damping = std::strtod(argv[++i], &end);
      if (*end != 0 || !(o.damping >= 0 && o.damping <= 10)) return Refuse(std::string("bad --damping: ") + argv[i]);
    } else if (a == "--internal-force-gain" && has_value) {
      o.internal_force_gain = std::strtod(argv[++i], &end);
      if (*end != 0 || !(o.internal_force_gain >= 0 && o.internal_force_gain <= 1)) {
        return Refuse(std::string("bad --internal-force-gain (0..1): ") + argv[i]);
      }
    } else if (a == "--tolerances") {
      o.tolerances = true;
      if (has_value && argv[i + 1][0] != '-') o.tolerances_file = argv[++i];
    } else if (a == "--every" && has_value) {
      o.every_s = std::strtod(argv[++i], &end);
      if (*end != 0 || !(o.every_s > 0)) return Refuse(std::string("bad --every: ") + argv[i]);
    } else if (a == "--critical") {
      o.critical = true;
    } else {
      return Refuse("unknown argument " + a + " (see the header of feedback_margin_main.cc)");
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (!ParseOptions(argc, argv, &options)) return 2;
  const std::string& scenario_name = options.scenario_name;
  std::vector<double>& masses = options.masses;
  const double bandwidth_hz = options.bandwidth_hz, share = options.share, direct = options.direct;
  const double every_s = options.every_s;
  const bool critical = options.critical;
  std::string path = sim::BuiltInScenarioPath(scenario_name);
  if (path.empty()) path = scenario_name;
  sim::Scenario scenario;
  std::string error;
  if (!sim::LoadScenario(path, &scenario, &error)) return Usage(error);
  robot::RobotModel robot;
  winch::WinchConfig config;
  if (!sim::LoadScenarioRobot(scenario, &robot, &error) || !sim::ApplyWinchParameters(scenario, &config, &error)) {
    return Usage(error);
  }
  if (bandwidth_hz > 0) config.feedback_bandwidth_hz = static_cast<float>(bandwidth_hz);
  sim::FeedbackLoopParameters p = sim::LoopParametersOf(scenario, config);
  if (share >= 0) p.measured_share = share;
  if (direct >= 0) p.direct_share = direct;
  if (options.damping >= 0) p.damping_gain = options.damping;
  if (p.measured_share == 0) p.measured_share = 1;  // the margin of the measured feedback the scenario could use
  p.internal_force_gain =
      (options.internal_force_gain >= 0 ? options.internal_force_gain : scenario.internal_force_gain) *
      p.measured_share;
  if (masses.empty()) masses.push_back(scenario.mass_kg);
  sim::ToleranceEnvelope envelope;
  if (options.tolerances) {
    if (!options.tolerances_file.empty()) scenario.tolerances_file = options.tolerances_file;
    const std::string envelope_path = sim::ToleranceEnvelopePath(scenario);
    if (envelope_path.empty()) return Usage("--tolerances: the robot has no tolerance envelope beside it");
    if (!sim::LoadToleranceEnvelope(envelope_path, &envelope, &error)) return Usage(error);
  }

  coordinator::Trajectory trajectory;
  std::vector<robot::Vector3> poses = scenario.waypoints_com_m;
  if (trajectory.Build(scenario.waypoints_com_m, scenario.limits, scenario.dwell_s, scenario.start_hold_s,
                       scenario.end_hold_s, &error)) {
    for (long k = 0; static_cast<double>(k) * every_s < trajectory.duration_s(); ++k) {
      poses.push_back(trajectory.Sample(static_cast<double>(k) * every_s).position_m);
    }
  }
  std::printf(
      "scenario %s, feedback share %.2f, direct share %.2f, estimator bandwidth %.3g Hz, position gain %.3g /s, "
      "null-space gain %.3g, damping %.0f N s/m%s\n",
      scenario.name.c_str(), p.measured_share, p.direct_share, p.estimator_bandwidth_hz, p.position_gain_per_s,
      p.internal_force_gain, p.linear_damping_n_s_per_m,
      options.tolerances ? (", over the tolerances of " + envelope.source_name).c_str() : "");
  std::printf("%28s %8s %10s %9s%s\n", "Pc (m)", "mass kg", "zeta_min", "f (Hz)",
              critical ? "  critical bandwidth (Hz)" : "");
  double worst = 1, worst_critical = 1e300;
  int failures = 0;
  for (double mass : masses) {
    robot::MassProperties body = robot.platform;
    body.mass_kg = mass;
    const coordinator::SetpointPlanner planner(robot, body, scenario.model);
    for (const robot::Vector3& pc : poses) {
      coordinator::PosePlan plan;
      if (!planner.Plan(pc, robot::Matrix3::Identity(), &plan, &error)) {
        std::printf("(%7.3f, %7.3f, %7.3f) %8.0f   infeasible: %s\n", pc.x(), pc.y(), pc.z(), mass, error.c_str());
        continue;
      }
      sim::FeedbackMargin margin;
      std::string corner;
      if (options.tolerances) {
        sim::RobustMargin robust;
        if (!sim::ComputeRobustFeedbackMargin(robot, body, plan, p, envelope, &robust, &error)) return Usage(error);
        margin = robust.worst;
        corner = "  at " + robust.corner;
      } else if (!sim::ComputeFeedbackMargin(robot, body, plan, p, &margin, &error)) {
        return Usage(error);
      }
      worst = std::fmin(worst, margin.least_damping_ratio);
      failures += margin.least_damping_ratio < sim::kMinFeedbackDampingRatio;
      std::printf("(%7.3f, %7.3f, %7.3f) %8.0f %10.4f %9.2f", pc.x(), pc.y(), pc.z(), mass, margin.least_damping_ratio,
                  margin.frequency_hz);
      if (critical) {
        const double c = sim::CriticalEstimatorBandwidth(robot, body, plan, p);
        worst_critical = std::fmin(worst_critical, c);
        std::printf("  %10.4f", c);
      }
      std::printf("%s\n", corner.c_str());
    }
  }
  std::printf("least damping ratio over the envelope: %.4f (limit %.2f)", worst, sim::kMinFeedbackDampingRatio);
  if (critical) std::printf("; lowest critical bandwidth %.4f Hz", worst_critical);
  std::printf("\n");
  return failures == 0 ? 0 : 1;
}
