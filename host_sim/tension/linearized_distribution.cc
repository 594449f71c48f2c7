#include "tension/linearized_distribution.h"

#include <cmath>

#include "bounded_qp.h"
#include "feasible_region.h"
#include "null_space.h"
#include "robot/wrench.h"
#include "violation_message.h"

namespace cdpr::tension {

namespace {

// m - n <= 2: the polygon (or interval, or point) of feasible_region.h.
Status DistributeOnPolygon(const TensionProblem& p, const NullSpaceForm& form, PolygonObjective objective,
                           const CableVector& lower, const CableVector& upper, Distribution* out) {
  FeasibleRegion region;
  if (Status s = BuildFeasibleRegion(form, lower, upper, 0.0, &region); s != Status::kOk) return s;
  if (region.empty) {
    FindLeastViolation(form, lower, upper, out);
    out->message = ViolationMessage(p, *out, "tbx");
    return Status::kInfeasible;
  }
  const Eigen::Vector2d lambda =
      objective == PolygonObjective::kCentroid
          ? RegionCentroid(region)
          // ||tbx||^2 = ||particular||^2 + ||lambda||^2: the closest polygon point to lambda = 0.
          : MinimizeQuadraticOnRegion(region, form, lower, upper, Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  out->horizontal_force_n = PointOf(form, lambda);
  return Status::kOk;
}

// m - n > 2: the feasible set is a polytope of dimension m - n. Its centroid is not computed (that needs its
// vertices, whose number grows combinatorially with m); the minimum-norm point is a convex QP, solved exactly.
Status DistributeInNullSpace(const TensionProblem& p, const NullSpaceForm& form, PolygonObjective objective,
                             const CableVector& lower, const CableVector& upper, Distribution* out) {
  const int k = form.redundancy;
  if (objective == PolygonObjective::kCentroid) {
    out->message = "m - n = " + std::to_string(k) +
                   ": the polygon centroid is defined for m - n <= 2; use PolygonObjective::kMinimumNorm or "
                   "DistributeNewton for more redundant cables";
    return Status::kUnsupportedRedundancy;
  }
  NullVector lambda;
  const Status s = MinimizeQuadraticOnBounds(form, lower, upper, NullMatrix::Identity(k, k), NullVector::Zero(k),
                                             &lambda, &out->message);
  if (s == Status::kInfeasible) {
    FindLeastViolationOnBounds(form, lower, upper, out);
    out->message = ViolationMessage(p, *out, "tbx");
    return s;
  }
  if (s != Status::kOk) return s;
  out->horizontal_force_n = PointOfNull(form, lambda);
  return Status::kOk;
}

}  // namespace

Status DistributeLinearized(const TensionProblem& p, PolygonObjective objective, Distribution* out) {
  Distribution& d = *out;
  d = Distribution{};
  if ((d.status = ValidateProblem(p, &d.message)) != Status::kOk) return d.status;
  const int m = p.cable_count;
  // (20): v_i = -tbz_i = slope_i tbx_i + constant_i with slope_i = -zb/xb, constant_i = -w L_i / 2.
  WrenchMatrix w(p.dof, m);
  Wrench f0 = Wrench::Zero(p.dof);
  CableVector slope(m), constant(m);
  for (int i = 0; i < m; ++i) {
    const robot::CableGeometry& g = p.cables[i];
    slope(i) = -g.height_m / g.span_m;
    constant(i) = -0.5 * p.weight_per_length_n_per_m * std::hypot(g.span_m, g.height_m);
    w.col(i) = robot::WrenchOfForce(robot::CableForceOnPlatform(g, 1.0, slope(i)), g.attachment_offset_m, p.dof);
    f0 += robot::WrenchOfForce(robot::CableForceOnPlatform(g, 0.0, constant(i)), g.attachment_offset_m, p.dof);
  }
  NullSpaceForm form;
  if ((d.status = DecomposeWrenchEquation(w, p.required_wrench_n - f0, &form, &d.message)) != Status::kOk) {
    return d.status;
  }
  const CableVector lower = CableVector::Constant(m, p.tension_min_n);
  const CableVector upper = CableVector::Constant(m, p.tension_max_n);
  if (form.redundancy > 2) {
    d.status = DistributeInNullSpace(p, form, objective, lower, upper, &d);
  } else {
    d.status = DistributeOnPolygon(p, form, objective, lower, upper, &d);
  }
  if (d.status == Status::kOk || d.status == Status::kInfeasible) {
    d.vertical_force_b_n = slope.cwiseProduct(d.horizontal_force_n) + constant;
    d.tension_b_n = (d.horizontal_force_n.array().square() + d.vertical_force_b_n.array().square()).sqrt().matrix();
  }
  return d.status;
}

}  // namespace cdpr::tension
