// The pieces (b) and (c) share: the catenary slopes at given horizontal forces, and the frozen-slope solve
// Phi(slopes): with tan(beta_i) held fixed the equilibrium J H = f is linear (papers/001 (4)), and Phi
// returns either its minimum-norm solution (papers/001 steps 2 and 4, H = J^+ W, bounds ignored) or its
// minimum-variance solution under the bounds (7) (papers/001 (8), step 6).
#pragma once

#include <string>

#include "tension/catenary_distribution.h"
#include "tension/problem.h"

namespace cdpr::tension {

// tan(beta_i) at B (papers/000 (17)) for every cable; kSlopeUndefined naming the cable when some H_i is
// outside the catenary's domain (H <= 0, non-finite, or so slack that nu = w xb / H > 50).
Status CatenarySlopes(const TensionProblem& p, const CableVector& horizontal_force_n, CableVector* tan_beta_b,
                      std::string* error);

// The same and d tan(beta_i) / d tbx_i, differentiating (13) of papers/000 implicitly in mu = w / tbx:
//   d tan(beta_b) / d tbx = -w sqrt(1 + tan_b^2) (zb - xb tan_a) / (tbx^2 (tan_b - tan_a)).
Status CatenarySlopesAndDerivatives(const TensionProblem& p, const CableVector& horizontal_force_n,
                                    CableVector* tan_beta_b, CableVector* d_tan_beta_b, std::string* error);

// Chord slopes zb / xb: the massless straight-line start of papers/001 step 2.
CableVector ChordSlopes(const TensionProblem& p);

// Phi, for any m - n (the polygon for m - n <= 2, bounded_qp.h beyond). kInfeasible fills out->violated (bounds on
// T at B), kSingularWrenchMatrix.
Status FrozenSlopeSolve(const TensionProblem& p, const CableVector& tan_beta_b, InnerSolve inner,
                        CableVector* horizontal_force_n, Distribution* out);

// Fills vertical_force_b_n, tension_b_n and the sagging cables of `out` from its horizontal forces with the
// catenary slopes.
void FillCatenaryForces(const TensionProblem& p, Distribution* out);

// One run of (b) or (c) at the problem's weight; `start` (optional) replaces the straight-line start.
using SolveFrom = Status (*)(const TensionProblem& p, const IterationOptions& options, const CableVector* start,
                             Distribution* out);
Status LiuQiuFrom(const TensionProblem& p, const IterationOptions& options, const CableVector* start,
                  Distribution* out);
Status NewtonFrom(const TensionProblem& p, const IterationOptions& options, const CableVector* start,
                  Distribution* out);

// options.branch applied to `solve` (branch_search.cc).
Status DistributeOnBranch(const TensionProblem& p, const IterationOptions& options, SolveFrom solve, Distribution* out);

}  // namespace cdpr::tension
