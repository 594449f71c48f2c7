// The massless straight-line model of papers/001 Section 4 (its T^s): step 2 of the algorithm alone, with the
// chord slopes, solved with the minimum-variance objective (8) under the bounds (7).
#include "catenary_solve.h"
#include "tension/catenary_distribution.h"
#include "violation_message.h"

namespace cdpr::tension {

Status DistributeStraightLine(const TensionProblem& p, Distribution* out) {
  Distribution& d = *out;
  d = Distribution{};
  if ((d.status = ValidateProblem(p, &d.message)) != Status::kOk) return d.status;
  const CableVector chord_slopes = ChordSlopes(p);
  CableVector h;
  ++d.inner_solves;
  if (Status s = FrozenSlopeSolve(p, chord_slopes, InnerSolve::kMinimumVariance, &h, &d); s != Status::kOk) {
    if (s == Status::kInfeasible) d.message = ViolationMessage(p, d, "tension T");
    d.status = s;
    return s;
  }
  d.horizontal_force_n = h;
  // Straight cables: the force on B is along the chord, v = -tbx zb / xb.
  d.vertical_force_b_n = -chord_slopes.cwiseProduct(h);
  d.tension_b_n = (h.array().square() + d.vertical_force_b_n.array().square()).sqrt().matrix();
  d.status = Status::kOk;
  return d.status;
}

}  // namespace cdpr::tension
