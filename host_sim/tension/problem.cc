#include "tension/problem.h"

#include <cmath>

#include "robot/wrench.h"

namespace cdpr::tension {

Status MakeProblem(const robot::RobotModel& robot, const robot::Pose& pose, const robot::MassProperties& body,
                   TensionProblem* out, std::string* error) {
  TensionProblem p;
  p.dof = robot.dof();
  p.cable_count = robot.cable_count;
  const robot::Status ik = robot::InverseKinematics(robot, pose, &p.cables);
  if (ik != robot::Status::kOk) {
    if (error != nullptr) *error = std::string("inverse kinematics failed: ") + robot::Name(ik);
    return Status::kBadInput;
  }
  p.required_wrench_n = -robot::GravityWrench(robot, pose, body);
  p.weight_per_length_n_per_m = robot.cable.weight_per_length_n_per_m;
  p.tension_min_n = robot.cable.tension_min_n;
  p.tension_max_n = robot.cable.tension_max_n;
  if (Status s = ValidateProblem(p, error); s != Status::kOk) return s;
  *out = p;
  return Status::kOk;
}

Status ValidateCatenaryProblem(const TensionProblem& p, std::string* error) {
  if (Status s = ValidateProblem(p, error); s != Status::kOk) return s;
  if (!(p.weight_per_length_n_per_m > 0)) {
    if (error != nullptr) {
      *error = "weight_per_length_n_per_m = " + std::to_string(p.weight_per_length_n_per_m) +
               ": the catenary methods need cables with weight (use (a) for massless cables)";
    }
    return Status::kBadInput;
  }
  return Status::kOk;
}

Status ValidateProblem(const TensionProblem& p, std::string* error) {
  const auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return Status::kBadInput;
  };
  if (p.dof != 3 && p.dof != 6) return fail("dof = " + std::to_string(p.dof) + ", expected 3 or 6");
  if (p.cable_count < p.dof || p.cable_count > kMaxCables || p.cables.count != p.cable_count) {
    return fail("cable_count = " + std::to_string(p.cable_count) + " (geometry has " + std::to_string(p.cables.count) +
                "), expected " + std::to_string(p.dof) + ".." + std::to_string(kMaxCables));
  }
  if (p.required_wrench_n.size() != p.dof || !p.required_wrench_n.allFinite()) {
    return fail("required_wrench_n has size " + std::to_string(p.required_wrench_n.size()) + " or a non-finite entry");
  }
  // w = 0 is the massless model: (a) is then the massless method of papers/000 [20]; (b), (c) need w > 0.
  if (!(std::isfinite(p.weight_per_length_n_per_m) && p.weight_per_length_n_per_m >= 0)) {
    return fail("weight_per_length_n_per_m = " + std::to_string(p.weight_per_length_n_per_m) + ", expected >= 0");
  }
  if (!(std::isfinite(p.tension_max_n) && p.tension_min_n > 0 && p.tension_min_n < p.tension_max_n)) {
    return fail("bounds [" + std::to_string(p.tension_min_n) + ", " + std::to_string(p.tension_max_n) +
                "] N, expected 0 < min < max < inf");
  }
  for (int i = 0; i < p.cable_count; ++i) {
    const robot::CableGeometry& g = p.cables[i];
    if (!(std::isfinite(g.span_m) && g.span_m > 0 && std::isfinite(g.height_m))) {
      return fail("cable " + std::to_string(i) + ": span_m = " + std::to_string(g.span_m) +
                  ", height_m = " + std::to_string(g.height_m) + " (a vertical cable has no catenary plane)");
    }
  }
  return Status::kOk;
}

}  // namespace cdpr::tension
