#include "calibration/pose_selection.h"

#include <Eigen/Dense>
#include <cstdlib>
#include <limits>
#include <string>

#include "calibration/synthetic_holds.h"
#include "coordinator/setpoint_planner.h"

namespace cdpr::calibration {

std::vector<robot::Pose> FeasibleCandidates(const robot::RobotModel& nominal, const robot::MassProperties& body,
                                            const CandidateGrid& grid) {
  robot::RobotModel narrowed = nominal;
  narrowed.cable.tension_min_n += grid.tension_margin_n;
  narrowed.cable.tension_max_n -= grid.tension_margin_n;
  const coordinator::SetpointPlanner planner(narrowed, body, coordinator::LengthModel::kOrder3);
  const int tilts = nominal.point_mass || grid.tilt_rad == 0 ? 1 : 7;
  std::vector<robot::Pose> out;
  auto at = [](double a, double b, int i, int n) { return a + (b - a) * i / std::max(1, n - 1); };
  for (int iz = 0; iz < grid.points(2); ++iz) {
    for (int iy = 0; iy < grid.points(1); ++iy) {
      for (int ix = 0; ix < grid.points(0); ++ix) {
        const robot::Vector3 com(at(grid.lo.x(), grid.hi.x(), ix, grid.points(0)),
                                 at(grid.lo.y(), grid.hi.y(), iy, grid.points(1)),
                                 at(grid.lo.z(), grid.hi.z(), iz, grid.points(2)));
        for (int t = 0; t < tilts; ++t) {
          robot::Vector3 angles = robot::Vector3::Zero();
          if (t > 0) angles((t - 1) / 2) = t % 2 == 1 ? grid.tilt_rad : -grid.tilt_rad;
          const robot::Matrix3 r = robot::RotationFromXyzEuler(angles);
          coordinator::PosePlan plan;
          if (planner.Plan(com, r, &plan, nullptr)) {
            out.push_back(robot::PoseFromCenterOfMass(com, r, body.center_of_mass_m));
          }
        }
      }
    }
  }
  return out;
}

namespace {

// The design's weight of each cable unknown: 1 / its target scale squared (pose_selection.h), 0 for the
// sensor offsets (nuisance parameters).
Eigen::VectorXd Weights(const std::vector<std::string>& names) {
  Eigen::VectorXd w(static_cast<Eigen::Index>(names.size()));
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string& n = names[c];
    const Eigen::Index i = static_cast<Eigen::Index>(c);
    if (n.find("encoder zero") != std::string::npos) w(i) = 1 / (0.2e-3 * 0.2e-3);
    else if (n.find("exit point") != std::string::npos) w(i) = 1 / (1e-3 * 1e-3);
    else if (n.find("EA0 factor") != std::string::npos) w(i) = 1 / (0.01 * 0.01);
    else w(i) = 0;
  }
  return w;
}

// The design's cost: the targets' weighted variances plus the static-error term, trace(W Cov) (W may be empty).
double Cost(const Eigen::MatrixXd& information, const Eigen::VectorXd& weights, const Eigen::MatrixXd& static_w) {
  const Eigen::LLT<Eigen::MatrixXd> llt(information);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd covariance = llt.solve(Eigen::MatrixXd::Identity(information.rows(), information.cols()));
  const double targets = covariance.diagonal().dot(weights);
  return static_w.size() == 0 ? targets : targets + (static_w.cwiseProduct(covariance)).sum();
}

// The coordinator's model with cable unknown `name` (CableInformation's naming) moved by h; false when the name
// is not a cable geometry or stiffness unknown (an offset, a gain, the mass: no plan depends on it).
bool Perturbed(const robot::RobotModel& nominal, const GaugeFrame& gauge, const std::string& name, double h,
               CoordinatorModel* model) {
  static const std::string kPrefix = "cable ";
  if (name.compare(0, kPrefix.size(), kPrefix) != 0) return false;
  const char* const number = name.c_str() + kPrefix.size();
  char* end = nullptr;
  const long cable = std::strtol(number, &end, 10);
  if (end == number || *end != ' ' || cable < 1 || cable > nominal.cable_count) return false;
  const int i = static_cast<int>(cable) - 1;
  const std::string w = end + 1;
  *model = CoordinatorModel{nominal, {}};
  static const char* const kAxis[] = {"exit point d", "exit point p", "exit point z"};
  for (int a = 0; a < 3; ++a) {
    if (w == kAxis[a]) {
      model->robot.exit_points_m.col(i) += h * gauge.basis.col(a);
      return true;
    }
  }
  if (w == "encoder zero") {
    model->encoder_zero_m[static_cast<std::size_t>(i)] = h;
    return true;
  }
  if (w == "EA0 factor") {
    model->robot.axial_stiffness_factor(i) *= 1 + h;
    return true;
  }
  return false;
}

// W of StaticErrorDesign over the unknowns `names`, scaled by 1 / scale^2.
bool StaticErrorWeights(const robot::RobotModel& nominal, const robot::MassProperties& body, const StaticErrorDesign& d,
                        const std::vector<std::string>& names, Eigen::MatrixXd* w, std::string* error) {
  constexpr double kStep = 1e-4;  // m, or relative: the error is linear to ~1e-4 of itself over it
  const int n = static_cast<int>(names.size());
  const int poses = static_cast<int>(d.working_poses.size());
  PlantTruth file;
  file.robot = nominal;
  file.body = body;
  const GaugeFrame gauge = MakeGaugeFrame(nominal);
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(poses), n);
  for (int c = 0; c < n; ++c) {
    CoordinatorModel plus, minus;
    if (!Perturbed(nominal, gauge, names[static_cast<std::size_t>(c)], kStep, &plus)) continue;
    Perturbed(nominal, gauge, names[static_cast<std::size_t>(c)], -kStep, &minus);
    std::vector<double> ignored;
    std::vector<robot::Vector3> ep, em;
    if (!StaticPositionErrors(plus, file, d.working_poses, &ignored, error, &ep) ||
        !StaticPositionErrors(minus, file, d.working_poses, &ignored, error, &em)) {
      *error = "static-error design: " + *error;
      return false;
    }
    for (int j = 0; j < poses; ++j) {
      s.block<3, 1>(3 * static_cast<Eigen::Index>(j), c) =
          (ep[static_cast<std::size_t>(j)] - em[static_cast<std::size_t>(j)]) / (2 * kStep);
    }
  }
  *w = s.transpose() * s / (poses * d.static_error_scale_m * d.static_error_scale_m);
  return true;
}

}  // namespace

bool SelectPoses(const robot::RobotModel& nominal, const robot::MassProperties& body,
                 const std::vector<robot::Pose>& candidates, int count, const SensorNoise& noise,
                 const CalibrationOptions& options, PoseSelection* out, std::string* error,
                 const StaticErrorDesign& static_error) {
  PlantTruth file;
  file.robot = nominal;
  file.body = body;
  std::vector<Eigen::MatrixXd> information;
  std::vector<robot::Pose> usable;
  std::vector<std::string> names;
  for (const robot::Pose& p : candidates) {
    std::vector<Hold> hold;
    std::string why;
    Eigen::MatrixXd info;
    if (!SimulateHolds(nominal, file, {p}, SensorNoise{}, 1, &hold, &why) ||
        !CableInformation(nominal, hold[0].samples, noise, options, &info, &names, &why)) {
      continue;  // the plant's statics or the catenary fails there: not a pose to hold at
    }
    information.push_back(info);
    usable.push_back(p);
  }
  if (static_cast<int>(usable.size()) < count) {
    *error = std::to_string(usable.size()) + " usable candidates for " + std::to_string(count) + " poses";
    return false;
  }
  const Eigen::VectorXd weights = Weights(names);
  Eigen::MatrixXd static_w;
  if (!static_error.working_poses.empty() &&
      !StaticErrorWeights(nominal, body, static_error, names, &static_w, error)) {
    return false;
  }
  // A weak prior (1 m, 1 m, factor 1 per unknown: far wider than any error) so that the first picks, which
  // alone cannot determine every unknown, still compare; it changes the final cost by ~1e-6 of itself.
  Eigen::MatrixXd total = Eigen::MatrixXd::Identity(weights.size(), weights.size());
  std::vector<bool> taken(usable.size(), false);
  out->poses.clear();
  for (int n = 0; n < count; ++n) {
    std::size_t best = usable.size();
    double best_cost = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < usable.size(); ++k) {
      if (taken[k]) continue;
      const double c = Cost(total + information[k], weights, static_w);
      if (c < best_cost) {
        best_cost = c;
        best = k;
      }
    }
    if (best == usable.size()) {
      *error = "no candidate keeps the information positive definite";
      return false;
    }
    taken[best] = true;
    total += information[best];
    out->poses.push_back(usable[best]);
    out->predicted_cost = best_cost;
  }
  return true;
}

}  // namespace cdpr::calibration
