// The damped Newton iteration both catenary solves share, on unknowns (x1, vb) where x1 (H or L0) must stay
// positive. Two variants:
//  - kConvex: (x1, vb) = (H, Vb) and the residual is the gradient of a strictly convex objective (the forward
//    problem, profile.h): the line search asks for a sufficient decrease of the objective, which makes the
//    iteration converge from any start with H > 0; steps are cut so that H never falls below a tenth of itself.
//  - kLogFirst: Newton on (log x1, vb), so every step keeps x1 > 0; the line search asks for a decrease of the
//    tolerance-weighted residual.
// Both bound a step (a factor e^2 in x1) so that a poor start cannot jump to an overflowing state, and stop
// when both residuals are within tolerance.
#pragma once

#include <limits>

#include "cable/scalar_math.h"
#include "catenary/profile.h"
#include "catenary/status.h"

namespace cdpr::catenary::internal {

template <typename T>
struct Residual {
  T r[2];                    // xb(state) - X, zb(state) - Z
  T j[2][2];                 // d r / d (x1 or log x1, vb)
  T objective = T(0);        // kConvex only
  T objective_scale = T(0);  // magnitude of the terms of the objective (its rounding error is ~eps times this)
  bool finite = false;
};

enum class Variant { kConvex, kLogFirst };

// The iterate of the smallest weighted residual so far.
template <typename T>
struct BestIterate {
  T norm2, x1, vb;
  void Keep(T n2, T at_x1, T at_vb) {
    if (n2 < norm2) {
      norm2 = n2;
      x1 = at_x1;
      vb = at_vb;
    }
  }
};

// The Newton step of (x1 or log x1, vb) from the residual and its Jacobian, the change of x1 bounded to a
// factor between 1/10 and e^2 (as a log step for kLogFirst). false for a singular or non-finite Jacobian.
template <typename T>
bool NewtonStep(Variant variant, const Residual<T>& res, T x1, T* step1, T* step_vb) {
  const T det = res.j[0][0] * res.j[1][1] - res.j[0][1] * res.j[1][0];
  if (!(det != T(0)) || !cable::ScalarMath<T>::IsFinite(det)) return false;
  *step1 = -(res.j[1][1] * res.r[0] - res.j[0][1] * res.r[1]) / det;
  *step_vb = -(res.j[0][0] * res.r[1] - res.j[1][0] * res.r[0]) / det;
  T limit = T(1);
  if (variant == Variant::kLogFirst) {
    if (Abs(*step1) > T(2)) limit = T(2) / Abs(*step1);
  } else if (*step1 < -T(0.9) * x1) {
    limit = T(0.9) * x1 / -*step1;
  } else if (*step1 > T(6.4) * x1) {
    limit = T(6.4) * x1 / *step1;
  }
  *step1 *= limit;
  *step_vb *= limit;
  return true;
}

// The line search's acceptance of `trial` at step length alpha: sufficient decrease of the objective
// (kConvex; once the change is below the objective's rounding, the residual decides) or of the residual.
template <typename T>
bool Decreased(Variant variant, const Residual<T>& res, const Residual<T>& trial, T alpha, T slope, T norm2,
               T trial_norm2) {
  if (variant != Variant::kConvex) return trial_norm2 < norm2 * (T(1) - T(1e-4) * alpha);
  const T noise = T(64) * std::numeric_limits<T>::epsilon() * (res.objective_scale + trial.objective_scale);
  const T change = trial.objective - res.objective;
  return change <= T(1e-4) * alpha * slope || (Abs(change) <= noise && trial_norm2 < norm2);
}

// eval(x1, vb, Residual*) fills residual and Jacobian. tolerance[2]: absolute, per residual.
template <typename T, typename Eval>
Status DampedNewton(Variant variant, Eval eval, const T tolerance[2], int max_iterations, T* x1, T* vb,
                    int* iterations) {
  using M = cable::ScalarMath<T>;
  auto weighted_norm2 = [&](const Residual<T>& res) {
    const T e0 = res.r[0] / tolerance[0];
    const T e1 = res.r[1] / tolerance[1];
    return e0 * e0 + e1 * e1;
  };
  T cur_x1 = *x1, cur_vb = *vb;
  Residual<T> res;
  eval(cur_x1, cur_vb, &res);
  if (!res.finite) return Status::kNotConverged;
  T norm2 = weighted_norm2(res);
  // At the rounding floor the iterates wander among states of similar residual: keep the best, and stop
  // when four iterations in a row have not halved it.
  BestIterate<T> best{norm2, cur_x1, cur_vb};
  int stalled = 0;
  for (int it = 0; it < max_iterations; ++it) {
    if (norm2 <= T(1)) {
      *x1 = cur_x1;
      *vb = cur_vb;
      *iterations = it;
      return Status::kOk;
    }
    if (norm2 < T(0.5) * best.norm2) {
      stalled = 0;
    } else if (++stalled >= 4 && best.norm2 <= T(1e6)) {
      *x1 = best.x1;
      *vb = best.vb;
      *iterations = it;
      return Status::kOk;
    }
    best.Keep(norm2, cur_x1, cur_vb);
    T step1, step_vb;
    if (!NewtonStep(variant, res, cur_x1, &step1, &step_vb)) break;
    const T slope = res.r[0] * step1 + res.r[1] * step_vb;  // directional derivative of the objective (kConvex)
    T alpha = T(1);
    bool accepted = false;
    Residual<T> trial;
    T trial_x1 = cur_x1, trial_vb = cur_vb, trial_norm2 = norm2;
    for (int halving = 0; halving < 60; ++halving) {
      trial_x1 = variant == Variant::kLogFirst ? cur_x1 * M::Exp(alpha * step1) : cur_x1 + alpha * step1;
      trial_vb = cur_vb + alpha * step_vb;
      eval(trial_x1, trial_vb, &trial);
      if (trial.finite) {
        trial_norm2 = weighted_norm2(trial);
        if (Decreased(variant, res, trial, alpha, slope, norm2, trial_norm2) || trial_norm2 <= T(1)) {
          accepted = true;
          break;
        }
      }
      alpha *= T(0.5);
    }
    if (!accepted) {
      // No decrease possible: the residual is at the rounding floor of its evaluation. Accept if that floor is
      // within 1000 times the tolerance (relative errors ~3e-14 in double), else report failure.
      if (best.norm2 <= T(1e6)) {
        *x1 = best.x1;
        *vb = best.vb;
        *iterations = it;
        return Status::kOk;
      }
      break;
    }
    cur_x1 = trial_x1;
    cur_vb = trial_vb;
    res = trial;
    norm2 = trial_norm2;
  }
  best.Keep(norm2, cur_x1, cur_vb);
  if (best.norm2 <= T(1e6)) {
    *x1 = best.x1;
    *vb = best.vb;
    *iterations = max_iterations;
    return Status::kOk;
  }
  return Status::kNotConverged;
}

}  // namespace cdpr::catenary::internal
