#include "sim/platform_statics.h"

#include <cmath>

#include <Eigen/Geometry>

#include "robot/inverse_kinematics.h"
#include "robot/wrench.h"

namespace cdpr::sim {

robot::Pose Perturb(const robot::Pose& pose, const Eigen::Matrix<double, 6, 1>& delta) {
  robot::Pose p = pose;
  p.position_m += delta.head<3>();
  const robot::Vector3 w = delta.tail<3>();
  const double angle = w.norm();
  if (angle > 0) p.rotation = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * pose.rotation;
  return p;
}

bool PlatformStatics::Residual(const robot::RobotModel& robot, const robot::MassProperties& body,
                               const double* lengths_m, const robot::Pose& pose, Vector6* r, std::string* error) {
  robot::CableGeometries g;
  const robot::Status s = robot::InverseKinematics(robot, pose, &g);
  if (s != robot::Status::kOk) {
    if (error != nullptr) *error = std::string("statics: inverse kinematics: ") + robot::StatusName(s);
    return false;
  }
  const catenary::CableProperties<double> props{robot.cable.weight_per_length_n_per_m, robot.cable.axial_stiffness_n};
  Vector6 sum = robot::GravityWrench(robot, pose, body);
  for (int i = 0; i < robot.cable_count; ++i) {
    catenary::CatenarySolution<double>& warm = warm_[static_cast<std::size_t>(i)];
    catenary::CatenarySolution<double> sol;
    const catenary::Status cs =
        catenary::SolveForward(catenary::PlaneEndpoint<double>{g[i].span_m, g[i].height_m}, lengths_m[i], props,
                               warm.horizontal_force_n > 0 ? &warm : nullptr, &sol);
    if (cs != catenary::Status::kOk) {
      if (error != nullptr) {
        *error = "statics: cable " + std::to_string(i + 1) + ": catenary " + catenary::StatusName(cs) +
                 " (L0 = " + std::to_string(lengths_m[i]) + " m, span " + std::to_string(g[i].span_m) + " m)";
      }
      return false;
    }
    warm = sol;
    const robot::Vector3 f = robot::CableForceOnPlatform(g[i], sol.horizontal_force_n, sol.vertical_force_b_n);
    sum += robot::WrenchOfForce(f, g[i].attachment_offset_m, 6);
  }
  *r = sum;
  return true;
}

bool PlatformStatics::RefreshJacobian(const robot::RobotModel& robot, const robot::MassProperties& body,
                                      const double* lengths_m, const robot::Pose& pose, std::string* error) {
  const double h = 1e-6;  // m and rad: the residual is smooth; 1e-6 balances truncation and rounding
  for (int k = 0; k < 6; ++k) {
    Vector6 d = Vector6::Zero();
    d(k) = h;
    Vector6 rp, rm;
    if (!Residual(robot, body, lengths_m, Perturb(pose, d), &rp, error)) return false;
    if (!Residual(robot, body, lengths_m, Perturb(pose, -d), &rm, error)) return false;
    jacobian_.col(k) = (rp - rm) / (2 * h);
  }
  lu_.compute(jacobian_);
  have_jacobian_ = lu_.isInvertible();
  if (!have_jacobian_ && error != nullptr) *error = "statics: singular stiffness (the platform is not held)";
  return have_jacobian_;
}

bool PlatformStatics::Solve(const robot::RobotModel& robot, const robot::MassProperties& body,
                            const double* lengths_m, const robot::Pose& start, robot::Pose* out, int* iterations,
                            std::string* error) {
  if (robot.point_mass) {
    if (error != nullptr) *error = "statics: the simulator's plant handles 6-DOF platforms only";
    return false;
  }
  robot::Pose pose = start;
  Vector6 r;
  if (!Residual(robot, body, lengths_m, pose, &r, error)) return false;
  accepted_ = warm_;
  if (!have_jacobian_ && !RefreshJacobian(robot, body, lengths_m, pose, error)) return false;
  int it = 0;
  double previous_norm = r.norm();
  bool refreshed = false;
  for (; it < 40; ++it) {
    if (r.head<3>().lpNorm<Eigen::Infinity>() < tolerance_n && r.tail<3>().lpNorm<Eigen::Infinity>() < tolerance_n) {
      *out = pose;
      *iterations = it;
      return true;
    }
    const Vector6 delta = -lu_.solve(r);
    robot::Pose next = Perturb(pose, delta);
    Vector6 rn;
    if (!Residual(robot, body, lengths_m, next, &rn, error)) return false;
    // A chord step that does not shrink the residual well means the kept Jacobian is stale: refresh it.
    if (rn.norm() > 0.5 * previous_norm && !refreshed) {
      if (!RefreshJacobian(robot, body, lengths_m, pose, error)) return false;
      refreshed = true;
      continue;
    }
    pose = next;
    r = rn;
    accepted_ = warm_;
    previous_norm = rn.norm();
  }
  if (error != nullptr) {
    *error = "statics: no equilibrium after 40 iterations (residual " + std::to_string(r.norm()) + ")";
  }
  return false;
}

}  // namespace cdpr::sim
