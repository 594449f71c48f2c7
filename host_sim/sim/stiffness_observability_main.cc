// stiffness_observability: how well the winches' measurements at rest determine EA0 (docs/feedback_design.md
// section 4), at a scenario's start pose and mass, for its sensors' noise (with the feedback frame's steps):
//   - dX at rest per 1 % of EA0 error: the pose the plant (forward statics, EA0 true) takes on lengths planned
//     with EA0 1 % high, against the pose on the lengths planned with EA0 right;
//   - the change of each cable's |tau_A| and slope at the true pose when EA0 changes by 1 % (the plant's
//     response at a fixed pose, against one sample's noise);
//   - the predicted 1-sigma of the EA0 factor from one sample (coordinator/stiffness_estimator.h's covariance,
//     pose unknown), with both sensors, tensions only and slopes only, and the samples N it takes for 1-sigma
//     of dX at rest <= 0.1 mm.
//   stiffness_observability [--scenario NAME|FILE]
// Exit 0, or 2 on bad arguments or a model that cannot be evaluated.
#include <cmath>
#include <cstdio>
#include <string>

#include "catenary/catenary.h"
#include "coordinator/setpoint_planner.h"
#include "coordinator/stiffness_estimator.h"
#include "coordinator/trajectory.h"
#include "robot/inverse_kinematics.h"
#include "sim/scenario.h"
#include "sim/scenario_robot.h"
#include "statics/forward_statics.h"

namespace {

using namespace cdpr;

int Fail(const std::string& message) {
  std::fprintf(stderr, "stiffness_observability: %s\n", message.c_str());
  return 2;
}

// The plant at rest on the lengths planned for Pc with EA0 x `model_factor`.
bool AtRest(const robot::RobotModel& truth, const robot::MassProperties& body, const robot::Vector3& pc,
            coordinator::LengthModel model, double model_factor, statics::Equilibrium* out, robot::CableVector* l0,
            robot::Pose* planned, std::string* error) {
  robot::RobotModel believed = truth;
  believed.cable.axial_stiffness_n *= model_factor;
  const coordinator::SetpointPlanner planner(believed, body, model);
  coordinator::PosePlan plan;
  if (!planner.Plan(pc, robot::Matrix3::Identity(), &plan, error)) return false;
  l0->resize(truth.cable_count);
  for (int i = 0; i < truth.cable_count; ++i) (*l0)(i) = plan.cable[static_cast<std::size_t>(i)].unstrained_length_m;
  *planned = plan.pose;
  return statics::SolveForwardStatics(truth, *l0, body, plan.pose, nullptr, out, error) == statics::Status::kOk;
}

bool Error(const std::string& what, std::string* error) {
  *error = what;
  return false;
}

// What 1 % of EA0 changes in each cable's measured tension and slope at the rest pose, against the noise.
bool PrintSignalPerCable(const robot::RobotModel& truth, const statics::Equilibrium& right,
                         const robot::CableVector& l0_right, const coordinator::StiffnessEstimatorConfig& noise,
                         std::string* error) {
  robot::CableGeometries g;
  if (robot::InverseKinematics(truth, right.pose, &g) != robot::Status::kOk) return Error("inverse kinematics", error);
  std::printf(
      "cable  L0 (m)  |tau_A| (N)  stretch (mm)  d|tau_A| per 1 %% EA0 (N, / noise)  dslope per 1 %% (mrad, / "
      "noise)\n");
  for (int i = 0; i < truth.cable_count; ++i) {
    const catenary::PlaneEndpoint<double> end{g[i].span_m, g[i].height_m};
    catenary::CatenarySolution<double> a, b;
    const double w = truth.cable.weight_per_length_n_per_m, ea = truth.cable.axial_stiffness_n;
    if (catenary::SolveForward<double>(end, l0_right(i), {w, ea}, nullptr, &a) != catenary::Status::kOk ||
        catenary::SolveForward<double>(end, l0_right(i), {w, 1.01 * ea}, nullptr, &b) != catenary::Status::kOk) {
      return Error("catenary of cable " + std::to_string(i + 1), error);
    }
    const double dt = b.tension_a_n - a.tension_a_n;
    const double ds =
        std::atan2(b.vertical_force_a_n, b.horizontal_force_n) - std::atan2(a.vertical_force_a_n, a.horizontal_force_n);
    std::printf("%5d  %6.3f  %11.1f  %12.2f  %12.2f (%6.1f)  %14.4f (%5.2f)\n", i + 1, l0_right(i), a.tension_a_n,
                a.tension_a_n * l0_right(i) / ea * 1e3, dt, dt / noise.tension_noise_n, ds * 1e3,
                ds / noise.slope_noise_rad);
  }

  return true;
}

// The estimator's predicted sigma from one sample, with tensions and slopes, and with each alone.
bool PrintEstimatorVariants(const robot::RobotModel& truth, const statics::Equilibrium& right,
                            const robot::CableVector& l0_right, const coordinator::StiffnessEstimatorConfig& noise,
                            double dx_per_percent_m, std::string* error) {
  struct Variant {
    const char* name;
    double tension_scale, slope_scale;
  };
  for (const Variant& v :
       {Variant{"tensions and slopes", 1, 1}, Variant{"tensions only", 1, 1e6}, Variant{"slopes only", 1e6, 1}}) {
    coordinator::StiffnessEstimatorConfig c = noise;
    c.tension_noise_n *= v.tension_scale;
    c.slope_noise_rad *= v.slope_scale;
    c.min_samples = 1;
    c.max_stiffness_sigma = 0.999;
    c.max_residual_rms = 1e9;
    coordinator::StiffnessEstimator estimator;
    if (!estimator.Init(truth, c, error)) return false;
    double t[robot::kMaxCables], s[robot::kMaxCables], l[robot::kMaxCables];
    for (int i = 0; i < truth.cable_count; ++i) {
      const catenary::CatenarySolution<double>& cs = right.cable[static_cast<std::size_t>(i)];
      t[i] = cs.tension_a_n;
      s[i] = std::atan2(cs.vertical_force_a_n, cs.horizontal_force_n);
      l[i] = l0_right(i);
    }
    if (!estimator.AddSample(t, s, l, error)) return false;
    coordinator::StiffnessEstimate e;
    estimator.Solve(right.pose, &e, error);
    if (e.status != coordinator::StiffnessEstimateStatus::kOk) return Error(v.name + std::string(": ") + *error, error);
    // dX sigma = sigma_factor [%] x dX per %; samples for 0.1 mm.
    const double dx_sigma_m = e.stiffness_factor_sigma * 100 * dx_per_percent_m;
    const double n = std::ceil(std::pow(dx_sigma_m / 0.1e-3, 2));
    std::printf(
        "%-20s: 1 sample: sigma of the EA0 factor %.4f %% (dX %.3f mm), position %.3f mm; "
        "N for dX sigma <= 0.1 mm: %.0f (%.2f s at 250 Hz)\n",
        v.name, e.stiffness_factor_sigma * 100, dx_sigma_m * 1e3, e.position_sigma_m * 1e3, n, n / 250);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_name = "feedback-ea0-minus-10";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--scenario" && i + 1 < argc) {
      scenario_name = argv[++i];
    } else {
      return Fail("unknown argument '" + a + "' (usage: stiffness_observability [--scenario NAME|FILE])");
    }
  }
  sim::Scenario scenario;
  std::string error;
  const std::string builtin = sim::BuiltInScenarioPath(scenario_name);
  if (!sim::LoadScenario(builtin.empty() ? scenario_name : builtin, &scenario, &error)) return Fail(error);
  robot::RobotModel truth;
  if (!sim::LoadScenarioRobot(scenario, &truth, &error)) return Fail(error);
  robot::MassProperties body = truth.platform;
  body.mass_kg = scenario.mass_kg;
  if (scenario.waypoints_com_m.empty()) return Fail("the scenario has no waypoints");
  const robot::Vector3 pc = scenario.waypoints_com_m.front();

  statics::Equilibrium right, high;
  robot::CableVector l0_right, l0_high;
  robot::Pose planned;
  if (!AtRest(truth, body, pc, scenario.model, 1.0, &right, &l0_right, &planned, &error) ||
      !AtRest(truth, body, pc, scenario.model, 1.01, &high, &l0_high, &planned, &error)) {
    return Fail(error);
  }
  const double dx_per_percent_m = (high.pose.position_m - right.pose.position_m).norm();

  const coordinator::StiffnessEstimatorConfig noise = scenario.stiffness_calibration.estimator;
  std::printf("%s: Pc (%.2f, %.2f, %.2f) m, %.0f kg, EA0 %.0f N; noise per sample %.3f N, %.4f mrad\n",
              scenario.name.c_str(), pc.x(), pc.y(), pc.z(), scenario.mass_kg, truth.cable.axial_stiffness_n,
              noise.tension_noise_n, noise.slope_noise_rad * 1e3);
  std::printf("dX at rest per 1 %% of EA0 error: %.3f mm\n", dx_per_percent_m * 1e3);

  if (!PrintSignalPerCable(truth, right, l0_right, noise, &error)) return Fail(error);
  if (!PrintEstimatorVariants(truth, right, l0_right, noise, dx_per_percent_m, &error)) return Fail(error);
  return 0;
}
