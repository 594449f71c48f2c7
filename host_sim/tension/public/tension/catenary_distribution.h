// Tension distribution with catenary cables (the slopes depend on the unknown horizontal forces):
//  (b) Liu & Qiu's iterative algorithm, papers/001 Section 3, steps 1-8, eqs. (3)-(8);
//  (c) a Newton solve of the same fixed-point problem.
//
// Both solve H = Phi(H), where Phi(H) is the frozen-slope solution of papers/001 (4), J(H) H' = f, with
// tan(gamma_i) taken at H (papers/001 (2) = papers/000 (17), the inextensible catenary; see
// tension/problem.h for the conventions), chosen by `inner`:
//  - kMinimumVariance (default): the minimum-variance solution (8) under the bounds (7) on T at B, i.e.
//    the optimisation of step 6 is done in every iteration; at the fixed point the result satisfies the
//    catenary equilibrium, the bounds and (8) for its own slopes.
//  - kMinimumNormThenOptimize: the paper taken literally: steps 3-5 iterate H = J(H)^+ f (minimum norm,
//    bounds ignored) and step 6 optimises (8) once in the null space of J(H^(j)). The optimised H_o has
//    slopes different from those of H^(j), so it does not satisfy the catenary equilibrium exactly (the
//    paper notes H_o ~ H^(j) only near symmetric poses); CheckDistribution shows the residual.
// Both start from the massless straight-line solution (step 2: tan(gamma^(0)) = c_i / l_i) and stop when
// ||H^(j) - H^(j-1)|| <= tolerance_n (step 5), which for (c) is the same test, ||Phi(H) - H||. By default
// each runs inside a continuation in the cable weight (BranchSearch below), every stage started from the last,
// so that the equilibrium returned is the one continuous with the straight-line solution; `iterations` and
// `inner_solves` then count all stages.
//
// (b) is a plain fixed-point iteration: it converges only where Phi is a contraction, and it stops when the
// frozen-slope problem of an iterate has no bounded solution. (c) applies Newton's method to the optimality
// conditions of that fixed point (stationarity of (8) with multipliers, the catenary equilibrium, the active
// bounds), with the analytic Jacobian from d tan(beta) / d tbx, a primal-dual active-set update and a
// backtracking line search that keeps every tbx in the catenary's domain (newton_distribution.cc). It never
// solves a frozen-slope problem on the way, and ends with (b)'s own test ||Phi(H) - H|| <= tolerance.
// `inner_solves` counts frozen-slope solves only: one run of (c) makes 2 (start and final test), its work is
// in its (m + n)-square Newton systems, one per iteration.
#pragma once

#include <array>

#include "tension/problem.h"

namespace cdpr::tension {

enum class InnerSolve {
  kMinimumVariance,
  kMinimumNormThenOptimize,
};

// Which equilibrium to return (see Branch in tension/problem.h).
enum class BranchSearch {
  // Default: continuation in the cable weight, w_s = s w for s from 1/16 to 1 in adaptive steps (halved when
  // the method fails or H jumps by more than 10 % of its largest entry, down to 1/4096), each stage started
  // from the last: the equilibrium continuous with the straight-line solution, labelled kContinuedFromStraightLine.
  // If that branch cannot be followed to the full weight (a fold, or the method stops on it), the result is the
  // failure of the last stage, its message saying at what fraction of the weight.
  kContinueFromStraightLine,
  // The method run once at the full weight from its own straight-line start (papers/001 step 2, the paper's
  // procedure): whatever equilibrium it converges to, labelled by comparison with the continued one ((c)'s
  // continuation): kContinuedFromStraightLine if within 1e-6 relative of it, else kSecondary (kUnchecked if
  // the continuation fails).
  kDirect,
};

// The history of (b)'s iteration, for showing how it converges or not (tension_compare): per iteration j,
// ||H^(j) - H^(j-1)|| and min_i H_i^(j). Fixed capacity; iterations beyond it are counted, not stored.
struct IterationTrace {
  static constexpr int kCapacity = 256;
  int count = 0;
  std::array<double, kCapacity> step_n{};
  std::array<double, kCapacity> smallest_horizontal_force_n{};
};

struct IterationOptions {
  InnerSolve inner = InnerSolve::kMinimumVariance;
  BranchSearch branch = BranchSearch::kContinueFromStraightLine;
  double tolerance_n = 1e-7;  // alpha of step 5
  int max_iterations = 200;
  // (b): the iteration is declared diverging once a step exceeds this multiple of the first step.
  double divergence_ratio = 1e3;
  IterationTrace* trace = nullptr;  // (b) only; optional; filled by the last run (the last stage of a continuation)
};

// (b). Statuses: kOk (converged), kDiverged, kSlopeUndefined (an iterate left the catenary's domain, which is
// how the divergence usually shows), kNotConverged (limit reached, steps neither growing nor below the
// tolerance: oscillation), kIterateInfeasible (the frozen-slope problem of some iterate H^(j-1) has no
// solution within the bounds, e.g. the massless start carries too little of the cables' weight), kInfeasible
// (already the massless start, step 2, has none), kSingularWrenchMatrix,
// kBadInput. Any number of redundant cables m - n (the frozen-slope solve: tension/linearized_distribution.h).
// `iterations`, `last_step_n` and `message` always say what happened.
Status DistributeLiuQiu(const TensionProblem& problem, const IterationOptions& options, Distribution* out);

// (c). Same statuses (kDiverged not used: Newton reports kNotConverged when the line search stalls).
Status DistributeNewton(const TensionProblem& problem, const IterationOptions& options, Distribution* out);

// Other equilibria, when asked for: every distinct solution (c) converges to from `start_count` starts around
// the main one (H_main scaled cable by cable by 2^u, u in [-3, 3] from a fixed pseudo-random sequence, so the
// result is reproducible), each passing CheckDistribution within 1e-6 N; out[0] is the main one (continued
// from the straight-line solution, options.branch ignored), the others labelled kSecondary in the order found.
// Returns how many were written (<= capacity), 0 if the main branch cannot be continued (out[0] says why).
// A search, not a proof: it may miss equilibria whose basin none of the starts reaches.
int FindEquilibria(const TensionProblem& problem, const IterationOptions& options, int start_count, Distribution* out,
                   int capacity);

// The massless straight-line model with the same objective (8) and bounds (7) on T: papers/001's T^s, and the
// start (step 2) of (b). w is ignored (may be 0).
Status DistributeStraightLine(const TensionProblem& problem, Distribution* out);

}  // namespace cdpr::tension
