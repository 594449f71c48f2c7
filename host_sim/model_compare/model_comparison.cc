#include "model_compare/model_comparison.h"

#include <algorithm>
#include <cmath>

#include "cable/catenary.h"
#include "catenary/catenary.h"
#include "robot/pose.h"
#include "tension/linearized_distribution.h"
#include "tension/nu_bound.h"
#include "tension/problem.h"

namespace cdpr::model_compare {
namespace {

using robot::CableVector;
using robot::Vector3;

bool Distribute(const robot::RobotModel& robot, const robot::Pose& pose, const robot::MassProperties& body,
                double weight_per_length, tension::Distribution* d, std::string* error,
                tension::NuBound* bound = nullptr) {
  tension::TensionProblem problem;
  if (tension::MakeProblem(robot, pose, body, &problem, error) != tension::Status::kOk) return false;
  // The bound of the cables as they are (weight w), whichever model the distribution uses.
  if (bound != nullptr) *bound = tension::NuMaxLowerBoundOfChords(problem);
  problem.weight_per_length_n_per_m = weight_per_length;
  if (tension::DistributeLinearized(problem, tension::PolygonObjective::kCentroid, d) != tension::Status::kOk) {
    *error =
        std::string("tension distribution (a), ") + (weight_per_length > 0 ? "(20)" : "massless") + ": " + d->message;
    return false;
  }
  return true;
}

// L0 of the exact elastic catenary (host_sim/catenary) of each cable at the horizontal forces of the
// simplified static analysis: the reference of dL, so that dL isolates each model's length error.
bool CatenaryReferenceLengths(const robot::RobotModel& robot, const robot::CableGeometries& g,
                              const CableVector& horizontal_force_n, CableVector* out, std::string* error) {
  out->resize(robot.cable_count);
  const cable::CableProperties<double> props{robot.cable.weight_per_length_n_per_m, robot.cable.axial_stiffness_n};
  for (int i = 0; i < robot.cable_count; ++i) {
    catenary::CatenarySolution<double> s;
    const auto status = catenary::SolveInverse<double>(cable::PlaneEndpoint<double>{g[i].span_m, g[i].height_m},
                                                       horizontal_force_n(i), props, nullptr, &s);
    if (status != catenary::Status::kOk) {
      *error = "exact catenary of cable " + std::to_string(i + 1) + ": " + catenary::Name(status);
      return false;
    }
    (*out)(i) = s.unstrained_length_m;
  }
  return true;
}

// A previous equilibrium helps Newton only when it is near; from far away it can lead it to another root.
constexpr double kWarmStartRadiusM = 0.05;

// Each cable's unstrained length under `model` at the distribution's forces, with the largest nu and eta.
bool ModelLengths(const robot::RobotModel& robot, const robot::CableGeometries& g, const tension::Distribution& d,
                  CableModelKind model, PoseComparison* r, std::string* error) {
  const int m = robot.cable_count;
  const double w = robot.cable.weight_per_length_n_per_m, ea = robot.cable.axial_stiffness_n;
  const cable::CableProperties<double> props{w, ea};
  for (int i = 0; i < m; ++i) {
    const cable::PlaneEndpoint<double> end{g[i].span_m, g[i].height_m};
    const double tbx = d.horizontal_force_n(i);
    double length = 0, max_tension = d.tension_b_n(i);
    cable::Status s = cable::Status::kOk;
    switch (model) {
      case CableModelKind::kMassless: s = cable::MasslessLength(end, &length); break;
      case CableModelKind::kElastic: s = cable::ElasticOnlyLength(end, d.tension_b_n(i), ea, &length); break;
      default: {
        cable::CableEvaluation<double> e{};  // untouched when Evaluate fails: read below either way
        const auto order = static_cast<cable::SeriesOrder>(static_cast<int>(model) - 1);
        s = cable::Evaluate(tbx, end, props, order, &e);
        length = e.unstrained_length_m;
        max_tension = e.max_tension_n;
      }
    }
    if (s != cable::Status::kOk) {
      *error = std::string("cable ") + std::to_string(i + 1) + ", model " + Name(model) + ": " + cable::Name(s);
      return false;
    }
    r->unstrained_length_m(i) = length;
    r->nu_max = std::max(r->nu_max, w * g[i].span_m / tbx);
    r->eta_max = std::max(r->eta_max, max_tension / ea);
  }
  return true;
}

}  // namespace

const char* Name(CableModelKind model) {
  switch (model) {
    case CableModelKind::kMassless: return "massless";
    case CableModelKind::kElastic: return "elastic";
    case CableModelKind::kSeriesOrder1: return "r1";
    case CableModelKind::kSeriesOrder2: return "r2";
    case CableModelKind::kSeriesOrder3: return "r3";
  }
  return "unknown";
}

bool ParseModel(const std::string& name, CableModelKind* out) {
  for (CableModelKind m : kAllModels) {
    if (name == Name(m)) {
      *out = m;
      return true;
    }
  }
  return false;
}

robot::MassProperties BodyWithMass(const robot::RobotModel& robot, double mass_kg) {
  robot::MassProperties body = robot.platform;
  // Inertia does not enter statics; scaled with the mass so that the body stays physically consistent.
  if (robot.platform.mass_kg > 0) body.inertia_at_com_kg_m2 *= mass_kg / robot.platform.mass_kg;
  body.mass_kg = mass_kg;
  return body;
}

bool ComparePose(const ComparisonInput& input, const Vector3& target_com_m, CableModelKind model,
                 statics::Equilibrium* warm, PoseComparison* out, std::string* error) {
  const robot::RobotModel& robot = *input.robot;
  const int m = robot.cable_count;
  const robot::Pose pose =
      robot::PoseFromCenterOfMass(target_com_m, robot::Matrix3::Identity(), input.body.center_of_mass_m);
  robot::CableGeometries g;
  if (robot::InverseKinematics(robot, pose, &g) != robot::Status::kOk) {
    *error = "inverse kinematics failed at the target pose";
    return false;
  }
  const bool massless_distribution = model == CableModelKind::kMassless || model == CableModelKind::kElastic;
  tension::Distribution d;
  tension::NuBound bound;
  if (!Distribute(robot, pose, input.body, massless_distribution ? 0.0 : robot.cable.weight_per_length_n_per_m, &d,
                  error, &bound)) {
    return false;
  }
  PoseComparison r;
  r.target_com_m = target_com_m;
  r.nu_max_lower_bound = bound.applies ? bound.nu_max_lower : 0.0;
  r.unstrained_length_m.resize(m);
  r.horizontal_force_n = d.horizontal_force_n;
  if (!ModelLengths(robot, g, d, model, &r, error)) return false;
  const double w = robot.cable.weight_per_length_n_per_m;
  tension::Distribution hefty = d;
  if (massless_distribution && !Distribute(robot, pose, input.body, w, &hefty, error)) return false;
  if (!CatenaryReferenceLengths(robot, g, hefty.horizontal_force_n, &r.catenary_unstrained_length_m, error)) {
    return false;
  }
  r.dl_m = (r.unstrained_length_m - r.catenary_unstrained_length_m).cwiseAbs().maxCoeff();

  statics::Equilibrium eq;
  std::string statics_error;
  const bool have_warm = warm != nullptr && warm->geometry.count == m &&
                         (warm->pose.position_m - pose.position_m).norm() < kWarmStartRadiusM;
  robot::RobotModel plant = robot;
  plant.cable.axial_stiffness_n *= input.plant_axial_stiffness_scale;
  if (statics::SolveForwardStatics(plant, r.unstrained_length_m, input.body, pose, have_warm ? warm : nullptr, &eq,
                                   &statics_error) != statics::Status::kOk) {
    *error = "plant (forward statics): " + statics_error;
    return false;
  }
  r.reached_com_m = eq.pose.position_m + eq.pose.rotation * input.body.center_of_mass_m;
  r.dx_m = (r.reached_com_m - target_com_m).norm();
  r.statics_iterations = eq.iterations;
  r.plant_tension_a_n.resize(m);
  r.plant_tension_b_n.resize(m);
  for (int i = 0; i < m; ++i) {
    r.plant_tension_a_n(i) = eq.cable[static_cast<std::size_t>(i)].tension_a_n;
    r.plant_tension_b_n(i) = eq.cable[static_cast<std::size_t>(i)].tension_b_n;
  }
  if (warm != nullptr) *warm = eq;
  *out = r;
  return true;
}

}  // namespace cdpr::model_compare
