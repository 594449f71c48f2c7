// A strictly convex quadratic over the bounds in null-space coordinates of any dimension k = m - n:
//   argmin 1/2 l^T G l + g^T l   subject to   lower <= particular + basis l <= upper,
// solved exactly (to rounding) by the dual active-set method of Goldfarb & Idnani (Math. Programming 27, 1983):
// it starts at the unconstrained minimum, adds one violated bound per step while keeping the multipliers of the
// active bounds >= 0, and proves infeasibility when a violated bound cannot be reached. Where the polygon of
// feasible_region.h exists (k <= 2) the tension methods keep using it; this is their solver for k > 2.
#pragma once

#include <Eigen/Core>

#include "null_space.h"
#include "tension/problem.h"

namespace cdpr::tension {

using NullVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxCables, 1>;
using NullMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxCables, kMaxCables>;

// kOk with *lambda the minimiser; kInfeasible when no lambda meets the bounds; kBadInput when G (k x k) is not
// positive definite; kNotConverged if the active set has not settled after a generous step limit (degenerate
// bounds cycling), `error` naming what happened.
[[nodiscard]] Status MinimizeQuadraticOnBounds(const NullSpaceForm& form, const CableVector& lower,
                                               const CableVector& upper, const NullMatrix& g_matrix,
                                               const NullVector& g_vector, NullVector* lambda, std::string* error);

// For an empty set: the smallest widening t* of all bounds (bisection on the feasibility of the widened set)
// and the point of least ||lambda|| there, whose largest bound excess is t*; writes the point and the bounds it
// violates into `out` (horizontal_force_n, violated, violated_count). The k > 2 counterpart of
// FindLeastViolation.
void FindLeastViolationOnBounds(const NullSpaceForm& form, const CableVector& lower, const CableVector& upper,
                                Distribution* out);

// particular + basis lambda for any k.
CableVector PointOfNull(const NullSpaceForm& form, const NullVector& lambda);

}  // namespace cdpr::tension
