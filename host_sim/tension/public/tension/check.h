// The check of any tension-distribution result: the equilibrium residual of the platform under a cable model
// and the bounds, recomputed from the horizontal forces alone (nothing the method reported is trusted); the
// catenary's slopes come from its own closed form (check.cc), not from the code the solvers use.
#pragma once

#include "tension/problem.h"

namespace cdpr::tension {

enum class CableModel {
  kLinearized,  // (20) of papers/000; bounds on tbx (24)
  kCatenary,    // inextensible catenary, papers/000 (17) = papers/001 (2); bounds on T at B (papers/001 (7))
};

struct [[nodiscard]] DistributionCheck {
  double force_residual_n = 0;        // |sum of cable forces - required force|; +inf if the model is undefined
  double moment_residual_n_m = 0;     // same for the moments at P (0 for a point mass)
  double largest_bound_excess_n = 0;  // max over cables and sides of (bound - value) or (value - bound); <= 0 inside
  int violated_count = 0;             // bounds exceeded by more than the tolerance of Passes()
  double max_tension_n = 0;           // kCatenary: largest tension along any cable (papers/001 (9)); else 0
};

DistributionCheck CheckDistribution(const TensionProblem& problem, CableModel model,
                                    const CableVector& horizontal_force_n);

// Residuals below force_tolerance_n (and the same number in N m for moments), bounds met within 1e-6 N.
bool Passes(const DistributionCheck& check, double force_tolerance_n);

}  // namespace cdpr::tension
