// (a) Simplified static analysis (papers/000 Section III, [13]): with the linear cable relation (20) the
// equilibrium is W(X) tbx = f - f0 (23), W's column i the wrench of (A_i - B_i) / xb_i and f0 the wrench of
// the half cable weights -w L_i / 2 e_z; bounds tau_min <= tbx_i <= tau_max (24).
//
// For m = n + 2 (CoGiRo: 8 cables, 6 DOF) the solutions form a polygon in the 2-D null-space coordinates
// (Lamaury & Gouttefarde, papers/000 ref. [20]); for m = n + 1 an interval; for m = n a point.
// The default answer is the polygon's centroid, as in [20]: it moves continuously with the pose and the
// wrench wherever the polygon has an interior (its vertices move continuously, and so does the area-weighted
// mean), and it keeps the largest margin to all bounds on average, which matters because tau_min is where
// (20) stops being valid (25) and tau_max is the safety limit. The minimum-norm point (smallest ||tbx||,
// least energy) is offered as an alternative: it is also continuous (a projection onto a moving convex set)
// but sits on the boundary, i.e. some cable at tau_min, whenever the unconstrained minimum-norm solution
// violates a bound.
// An empty polygon gives Status::kInfeasible and the bounds violated at the least-violating point.
//
// For m > n + 2 the feasible set is a polytope of dimension m - n: the centroid is not computed there
// (kUnsupportedRedundancy, the message naming m - n); the minimum-norm point is, as a convex QP
// (bounded_qp.h), and so is the least-violating point of an empty set.
#pragma once

#include "tension/problem.h"

namespace cdpr::tension {

enum class PolygonObjective {
  kCentroid,     // area centroid of the feasible polygon (midpoint of the interval for m = n + 1)
  kMinimumNorm,  // the feasible point of least ||tbx||
};

// kOk, kInfeasible, kSingularWrenchMatrix, kUnsupportedRedundancy (kCentroid with m - n > 2), kBadInput.
Status DistributeLinearized(const TensionProblem& problem, PolygonObjective objective, Distribution* out);

}  // namespace cdpr::tension
