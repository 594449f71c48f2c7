// A lower bound on nu_max = max_i w xb_i / tbx_i (papers/000 (35)) from the vertical balance alone, for any
// tension distribution of a suspended robot (every exit point A_i above its attachment B_i, zb_i < 0).
//
// Every cable pulls the platform up by v_i = tbx_i |zb_i| / xb_i - W_i / 2 under the linear relation (20)
// (W_i = w L_i, L_i the chord), and by at least that much for an inelastic or elastic catenary whose lowest
// point is B (W_i then its weight w L0_i: the slope at B is at most the chord slope by less than half the
// slope change W_i / tbx_i, because the vertical force grows along the cable as a convex function of x while
// the slope does not change sign). The platform's vertical balance sum_i v_i = f_z then gives
//     f_z + sum_i W_i / 2 >= sum_i w |zb_i| / nu_i >= w sum_i |zb_i| / nu_max,
//     nu_max >= w sum_i |zb_i| / (f_z + sum_i W_i / 2).
// A distribution below the bound is not an equilibrium of those models, or has some cable sagging below its
// attachment (lowest point strictly between its ends), where the cable pulls the platform down.
#pragma once

#include "tension/problem.h"

namespace cdpr::tension {

struct NuBound {
  bool applies = false;     // false when some zb_i >= 0, w = 0 or the denominator is not positive
  double nu_max_lower = 0;  // the bound when `applies`
};

// With the cables' weights W_i = w * cable_length_m(i) (chord for (20), unstrained length for a catenary).
NuBound NuMaxLowerBound(const TensionProblem& problem, const CableVector& cable_length_m);

// With the chords (the pose alone, model (20)).
NuBound NuMaxLowerBoundOfChords(const TensionProblem& problem);

// nu_max of a distribution, max_i w xb_i / tbx_i; +inf if some tbx_i <= 0.
double NuMax(const TensionProblem& problem, const CableVector& horizontal_force_n);

}  // namespace cdpr::tension
