// (b) papers/001 Section 3, steps 1-8.
#include <cmath>

#include "catenary_solve.h"
#include "tension/catenary_distribution.h"
#include "violation_message.h"

namespace cdpr::tension {

Status DistributeLiuQiu(const TensionProblem& p, const IterationOptions& options, Distribution* out) {
  return DistributeOnBranch(p, options, &LiuQiuFrom, out);
}

Status LiuQiuFrom(const TensionProblem& p, const IterationOptions& options, const CableVector* start,
                  Distribution* out) {
  Distribution& d = *out;
  d = Distribution{};
  if ((d.status = ValidateCatenaryProblem(p, &d.message)) != Status::kOk) return d.status;
  const auto fail = [&](Status s, const std::string& what) {
    d.status = s;
    d.message = "iteration " + std::to_string(d.iterations) + ": " + what;
    FillCatenaryForces(p, &d);
    return s;
  };
  // Step 2 (unless started elsewhere): massless straight-line slopes tan(gamma^(0)) = c_i / l_i, H^(0) = Phi(J^(0)).
  CableVector h;
  if (start != nullptr) {
    h = *start;
  } else {
    ++d.inner_solves;
    if (Status s = FrozenSlopeSolve(p, ChordSlopes(p), options.inner, &h, &d); s != Status::kOk) {
      if (s == Status::kInfeasible) d.message = ViolationMessage(p, d, "tension T");
      d.status = s;
      return s;
    }
  }
  d.horizontal_force_n = h;
  if (options.trace != nullptr) options.trace->count = 0;
  double first_step = 0;
  CableVector slopes;
  bool converged = false;
  while (d.iterations < options.max_iterations) {
    ++d.iterations;
    // Step 3: slopes (2) at H^(j-1); step 4: H^(j) from (4) with J^(j).
    std::string why;
    if (Status s = CatenarySlopes(p, d.horizontal_force_n, &slopes, &why); s != Status::kOk) return fail(s, why);
    CableVector next;
    ++d.inner_solves;
    if (Status s = FrozenSlopeSolve(p, slopes, options.inner, &next, &d); s != Status::kOk) {
      if (s != Status::kInfeasible) return fail(s, d.message);
      return fail(Status::kIterateInfeasible, "with the slopes of H^(j-1), " + ViolationMessage(p, d, "tension T"));
    }
    d.last_step_n = (next - d.horizontal_force_n).norm();
    if (IterationTrace* t = options.trace; t != nullptr) {
      if (t->count < IterationTrace::kCapacity) {
        t->step_n[static_cast<std::size_t>(t->count)] = d.last_step_n;
        t->smallest_horizontal_force_n[static_cast<std::size_t>(t->count)] = next.minCoeff();
      }
      ++t->count;
    }
    if (!std::isfinite(d.last_step_n)) return fail(Status::kDiverged, "non-finite horizontal forces");
    d.horizontal_force_n = next;
    if (d.iterations == 1) first_step = d.last_step_n;
    // Step 5: ||H^(j) - H^(j-1)|| <= alpha.
    if (d.last_step_n <= options.tolerance_n) {
      converged = true;
      break;
    }
    if (d.last_step_n > options.divergence_ratio * first_step) {
      return fail(Status::kDiverged,
                  "step " + Num(d.last_step_n) + " N after a first step of " + Num(first_step) + " N");
    }
  }
  if (!converged) {
    return fail(Status::kNotConverged,
                "limit reached, last step " + Num(d.last_step_n) + " N > " + Num(options.tolerance_n) + " N");
  }
  // Step 6: the optimisation (8) under (7) in the null space of J(H^(j)) (a no-op up to the tolerance when it
  // already ran inside the iteration); step 7: T_i from (6).
  std::string why;
  if (Status s = CatenarySlopes(p, d.horizontal_force_n, &slopes, &why); s != Status::kOk) return fail(s, why);
  CableVector optimised;
  ++d.inner_solves;
  if (Status s = FrozenSlopeSolve(p, slopes, InnerSolve::kMinimumVariance, &optimised, &d); s != Status::kOk) {
    return fail(s, s == Status::kInfeasible ? ViolationMessage(p, d, "tension T") : d.message);
  }
  d.horizontal_force_n = optimised;
  FillCatenaryForces(p, &d);
  d.status = Status::kOk;
  d.message.clear();
  return d.status;
}

}  // namespace cdpr::tension
