#include "coordinator/setpoint_planner.h"

#include <Eigen/SVD>
#include <cmath>

#include "cable/catenary.h"
#include "cable/length_sensitivity.h"
#include "robot/wrench.h"
#include "tension/linearized_distribution.h"
#include "tension/problem.h"

namespace cdpr::coordinator {

bool ParseLengthModel(const std::string& text, LengthModel* out) {
  if (text == "massless") *out = LengthModel::kMassless;
  else if (text == "elastic") *out = LengthModel::kElastic;
  else if (text == "1" || text == "order-1") *out = LengthModel::kOrder1;
  else if (text == "2" || text == "order-2") *out = LengthModel::kOrder2;
  else if (text == "3" || text == "order-3") *out = LengthModel::kOrder3;
  else return false;
  return true;
}

const char* Name(LengthModel model) {
  switch (model) {
    case LengthModel::kMassless: return "massless";
    case LengthModel::kElastic: return "elastic";
    case LengthModel::kOrder1: return "order-1";
    case LengthModel::kOrder2: return "order-2";
    case LengthModel::kOrder3: return "order-3";
  }
  return "unknown";
}

namespace {

cable::SeriesOrder OrderOf(LengthModel model) {
  switch (model) {
    case LengthModel::kOrder1: return cable::SeriesOrder::kMassOnly;
    case LengthModel::kOrder2: return cable::SeriesOrder::kMassAndElastic;
    default: return cable::SeriesOrder::kThirdOrder;
  }
}

}  // namespace

bool NullSpaceLengthCorrection(const robot::RobotModel& robot, const PosePlan& plan, LengthModel model,
                               const double* measured_horizontal_force_n, double gain, double* length_delta_m) {
  const int m = plan.cable_count;
  robot::CableGeometries g;
  if (robot::InverseKinematics(robot, plan.pose, &g) != robot::Status::kOk) return false;
  const robot::WrenchMatrix w = robot::HorizontalForceWrenchMatrix(robot, g);
  if (w.cols() <= w.rows()) return false;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(w), Eigen::ComputeFullV);
  const Eigen::MatrixXd basis = svd.matrixV().rightCols(w.cols() - w.rows());
  Eigen::VectorXd e(m);
  for (int i = 0; i < m; ++i) {
    e(i) = measured_horizontal_force_n[i] - plan.cable[static_cast<std::size_t>(i)].horizontal_force_n;
  }
  const Eigen::VectorXd e_null = basis * (basis.transpose() * e);
  for (int i = 0; i < m; ++i) {
    double slope = 0;
    if (!UnstrainedLengthPerForce(robot, plan.cable[static_cast<std::size_t>(i)], model, &slope)) return false;
    length_delta_m[i] = -gain * slope * e_null(i);
  }
  return true;
}

bool UnstrainedLengthPerForce(const robot::RobotModel& robot, const CableSetpointPlan& c, LengthModel model,
                              double* m_per_n) {
  const cable::CableProperties<double> props{robot.cable.weight_per_length_n_per_m, robot.cable.axial_stiffness_n};
  const cable::PlaneEndpoint<double> end{c.span_m, c.height_m};
  // The closed-form derivative of (31) the winches use too (cable/length_sensitivity.h).
  cable::LengthSensitivity<double> sensitivity{};
  if (cable::EvaluateLengthSensitivity(c.horizontal_force_n, end, props, OrderOf(model), &sensitivity) !=
      cable::Status::kOk) {
    return false;
  }
  *m_per_n = sensitivity.length_per_force_m_per_n;
  return true;
}

bool SetpointPlanner::Plan(const robot::Vector3& center_of_mass_m, const robot::Matrix3& rotation, PosePlan* out,
                           std::string* error, const robot::Vector3& acceleration_m_per_s2,
                           const robot::Vector3& angular_velocity_rad_per_s,
                           const robot::Vector3& angular_acceleration_rad_per_s2) const {
  const robot::Pose pose = robot::PoseFromCenterOfMass(center_of_mass_m, rotation, body_.center_of_mass_m);
  tension::TensionProblem problem;
  std::string message;
  if (tension::MakeProblem(robot_, pose, body_, &problem, &message) != tension::Status::kOk) {
    if (error != nullptr) *error = "tension problem: " + message;
    return false;
  }
  if (!acceleration_m_per_s2.isZero(0)) {
    // Newton: the cables supply m a on top of carrying the weight, through Pc.
    problem.required_wrench_n +=
        robot::WrenchOfForce(body_.mass_kg * acceleration_m_per_s2, rotation * body_.center_of_mass_m, robot_.dof());
  }
  if (robot_.dof() == 6 && !(angular_velocity_rad_per_s.isZero(0) && angular_acceleration_rad_per_s2.isZero(0))) {
    const robot::Matrix3 inertia = rotation * body_.inertia_at_com_kg_m2 * rotation.transpose();
    const robot::Vector3& w = angular_velocity_rad_per_s;
    problem.required_wrench_n.tail<3>() += inertia * angular_acceleration_rad_per_s2 + w.cross(inertia * w);
  }
  tension::Distribution d;
  // The centroid keeps every cable away from both bounds, but it exists only for m - n <= 2 (the polygon);
  // with more redundant cables the minimum-norm point of the same set is the exact answer the QP gives.
  const tension::PolygonObjective objective = problem.cable_count - robot_.dof() <= 2
                                                  ? tension::PolygonObjective::kCentroid
                                                  : tension::PolygonObjective::kMinimumNorm;
  const tension::Status s = tension::DistributeLinearized(problem, objective, &d);
  if (s != tension::Status::kOk) {
    if (error != nullptr) *error = std::string("tension distribution: ") + tension::Name(s) + ": " + d.message;
    return false;
  }
  PosePlan plan;
  plan.pose = pose;
  plan.cable_count = robot_.cable_count;
  for (int i = 0; i < robot_.cable_count; ++i) {
    const robot::CableGeometry& g = problem.cables[i];
    CableSetpointPlan& c = plan.cable[static_cast<std::size_t>(i)];
    c.span_m = g.span_m;
    c.height_m = g.height_m;
    c.horizontal_force_n = d.horizontal_force_n(i);
    // Each cable's own EA0 (a calibrated robot file's cable_axial_stiffness_factor; 1 otherwise).
    const cable::CableProperties<double> props{robot_.cable.weight_per_length_n_per_m, robot_.AxialStiffnessN(i)};
    cable::CableEvaluation<double> e{};
    const cable::Status cs = cable::Evaluate(c.horizontal_force_n, cable::PlaneEndpoint<double>{g.span_m, g.height_m},
                                             props, OrderOf(model_), &e);
    if (cs != cable::Status::kOk) {
      if (error != nullptr) *error = "cable " + std::to_string(i) + ": cable model: " + cable::Name(cs);
      return false;
    }
    c.tension_b_n = e.tension_b_n;
    c.nu = e.nu;
    c.eta = e.eta;
    switch (model_) {
      case LengthModel::kMassless: c.unstrained_length_m = g.chord_m; break;
      case LengthModel::kElastic:
        c.unstrained_length_m = g.chord_m / (1 + e.tension_b_n / props.axial_stiffness_n);
        break;
      default: c.unstrained_length_m = e.unstrained_length_m; break;
    }
    plan.nu_max = std::fmax(plan.nu_max, c.nu);
    plan.eta_max = std::fmax(plan.eta_max, c.eta);
  }
  *out = plan;
  return true;
}

}  // namespace cdpr::coordinator
