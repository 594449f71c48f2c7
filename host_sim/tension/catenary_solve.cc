#include "catenary_solve.h"

#include <cmath>

#include "bounded_qp.h"
#include "cable/catenary.h"
#include "feasible_region.h"
#include "null_space.h"
#include "robot/wrench.h"
#include "violation_message.h"

namespace cdpr::tension {

Status CatenarySlopes(const TensionProblem& p, const CableVector& h, CableVector* tan_beta_b, std::string* error) {
  return CatenarySlopesAndDerivatives(p, h, tan_beta_b, nullptr, error);
}

Status CatenarySlopesAndDerivatives(const TensionProblem& p, const CableVector& h, CableVector* tan_beta_b,
                                    CableVector* d_tan_beta_b, std::string* error) {
  tan_beta_b->resize(p.cable_count);
  if (d_tan_beta_b != nullptr) d_tan_beta_b->resize(p.cable_count);
  for (int i = 0; i < p.cable_count; ++i) {
    const robot::CableGeometry& g = p.cables[i];
    cable::EndSlopes<double> s;
    const cable::Status status =
        cable::Slopes(h(i), cable::PlaneEndpoint<double>{g.span_m, g.height_m}, p.weight_per_length_n_per_m, &s);
    if (status != cable::Status::kOk) {
      if (error != nullptr) {
        *error = "cable " + std::to_string(i) + ": tbx = " + Num(h(i)) + " N has no catenary slope (" +
                 cable::Name(status) + ")";
      }
      return Status::kSlopeUndefined;
    }
    (*tan_beta_b)(i) = s.tan_beta_b;
    if (d_tan_beta_b != nullptr) {
      const double w = p.weight_per_length_n_per_m;
      (*d_tan_beta_b)(i) = -w * std::sqrt(1.0 + s.tan_beta_b * s.tan_beta_b) * (g.height_m - g.span_m * s.tan_beta_a) /
                           (h(i) * h(i) * (s.tan_beta_b - s.tan_beta_a));
    }
  }
  return Status::kOk;
}

CableVector ChordSlopes(const TensionProblem& p) {
  CableVector s(p.cable_count);
  for (int i = 0; i < p.cable_count; ++i) s(i) = p.cables[i].height_m / p.cables[i].span_m;
  return s;
}

Status FrozenSlopeSolve(const TensionProblem& p, const CableVector& tan_beta_b, InnerSolve inner,
                        CableVector* horizontal_force_n, Distribution* out) {
  const int m = p.cable_count;
  WrenchMatrix j(p.dof, m);  // papers/001 (4): column i = wrench of the force per unit H_i
  for (int i = 0; i < m; ++i) {
    const robot::CableGeometry& g = p.cables[i];
    j.col(i) = robot::WrenchOfForce(robot::CableForceOnPlatform(g, 1.0, -tan_beta_b(i)), g.attachment_offset_m, p.dof);
  }
  NullSpaceForm form;
  if (Status s = DecomposeWrenchEquation(j, p.required_wrench_n, &form, &out->message); s != Status::kOk) return s;
  if (inner == InnerSolve::kMinimumNormThenOptimize) {  // H = J^+ W: the minimum-norm solution
    *horizontal_force_n = form.particular;
    return Status::kOk;
  }
  // (7) on T_i = H_i sqrt(1 + tan^2) (6) is a bound on H_i while the slope is frozen.
  const CableVector secant = (1.0 + tan_beta_b.array().square()).sqrt();
  const CableVector lower = p.tension_min_n / secant.array();
  const CableVector upper = p.tension_max_n / secant.array();
  // (8): m var(H) = ||P H||^2 with P = I - 1 1^T / m; in lambda: 1/2 l^T (N^T P N) l + (N^T P p)^T l.
  const int k = form.redundancy;
  NullBasis centred = form.basis;
  centred.rowwise() -= form.basis.colwise().mean();
  const NullMatrix g_matrix = form.basis.transpose() * centred;
  const NullVector g_vector = centred.transpose() * form.particular;
  Status s = Status::kOk;
  if (k > 2) {
    NullVector lambda;
    s = MinimizeQuadraticOnBounds(form, lower, upper, g_matrix, g_vector, &lambda, &out->message);
    if (s == Status::kOk) *horizontal_force_n = PointOfNull(form, lambda);
    if (s == Status::kInfeasible) FindLeastViolationOnBounds(form, lower, upper, out);
  } else {
    FeasibleRegion region;
    if ((s = BuildFeasibleRegion(form, lower, upper, 0.0, &region)) != Status::kOk) return s;
    if (region.empty) {
      FindLeastViolation(form, lower, upper, out);
      s = Status::kInfeasible;
    } else {
      Eigen::Matrix2d g2 = Eigen::Matrix2d::Identity();
      Eigen::Vector2d g2_vector = Eigen::Vector2d::Zero();
      g2.topLeftCorner(k, k) = g_matrix;
      g2_vector.head(k) = g_vector;
      *horizontal_force_n = PointOf(form, MinimizeQuadraticOnRegion(region, form, lower, upper, g2, g2_vector));
    }
  }
  if (s == Status::kInfeasible) {
    for (int i = 0; i < out->violated_count; ++i) {  // report the excess in tension, the bounded quantity
      ViolatedBound& v = out->violated[static_cast<std::size_t>(i)];
      v.excess_n *= secant(v.cable);
    }
  }
  return s;
}

void FillCatenaryForces(const TensionProblem& p, Distribution* out) {
  CableVector s;
  out->vertical_force_b_n = CableVector::Constant(p.cable_count, NAN);
  out->tension_b_n = CableVector::Constant(p.cable_count, NAN);
  out->sagging_count = 0;
  if (CatenarySlopes(p, out->horizontal_force_n, &s, nullptr) != Status::kOk) return;
  out->vertical_force_b_n = -out->horizontal_force_n.cwiseProduct(s);
  out->tension_b_n = out->horizontal_force_n.cwiseProduct((1.0 + s.array().square()).sqrt().matrix());
  for (int i = 0; i < p.cable_count; ++i) {
    const robot::CableGeometry& g = p.cables[i];
    cable::EndSlopes<double> e;
    if (cable::Slopes(out->horizontal_force_n(i), cable::PlaneEndpoint<double>{g.span_m, g.height_m},
                      p.weight_per_length_n_per_m, &e) == cable::Status::kOk &&
        e.tan_beta_a < 0 && e.tan_beta_b > 0) {
      out->sagging_cables[static_cast<std::size_t>(out->sagging_count++)] = i;
    }
  }
}

}  // namespace cdpr::tension
