// The exact elastic catenary of one cable (Irvine; papers/000 (1)-(3)), A at (0, 0), B at (X, Z), X > 0,
// z up. Templated on the scalar: double for the simulator, long double (or __float128 with its ScalarMath)
// as the exact-model reference of the firmware's closed forms.
//
// Forces (signs as the command-line tool prints them): H = tau_bx > 0; the vertical components of the force
// the cable exerts on end A and on end B, positive upward: FAz = Va = tau_bz - w L0, FBz = -tau_bz.
//
// EA = +inf is an inextensible cable. Every solve reports kNotConverged rather than return an inaccurate
// result; on success the residuals of (1a), (1b) at s = 0 are within a few ulps of X and of |Z| + chord.
#pragma once

#include <limits>

#include "cable/cable_types.h"
#include "cable/scalar_math.h"
#include "catenary/initial_guess.h"
#include "catenary/newton.h"
#include "catenary/profile.h"
#include "catenary/status.h"

namespace cdpr::catenary {

using cable::CableProperties;  // w, EA
using cable::PlaneEndpoint;    // X (span), Z (height)

template <typename T>
struct CatenarySolution {
  T horizontal_force_n = T(0);   // H
  T vertical_force_a_n = T(0);   // FAz, on A, upward positive
  T vertical_force_b_n = T(0);   // FBz, on B, upward positive
  T unstrained_length_m = T(0);  // L0
  T tension_a_n = T(0);          // |tau| at A
  T tension_b_n = T(0);          // |tau| at B
  int iterations = 0;            // Newton iterations (0 when the warm start already satisfied the tolerance)
};

// How the cable end force responds to a move of B at fixed L0: the stiffness (inverse of the flexibility
// d(xb, zb)/d(H, tau_bz)). The force on B is (-H, FBz) in the cable plane.
template <typename T>
struct EndStiffness {
  T dh_dspan, dh_dheight;      // dH / dX, dH / dZ
  T dfbz_dspan, dfbz_dheight;  // dFBz / dX, dFBz / dZ
};

inline constexpr int kMaxIterations = 100;

namespace internal {

template <typename T>
Status ValidateCommon(const PlaneEndpoint<T>& end, const CableProperties<T>& cable) {
  using M = cable::ScalarMath<T>;
  if (!M::IsFinite(end.span_m) || !M::IsFinite(end.height_m) || !M::IsFinite(cable.weight_per_length_n_per_m)) {
    return Status::kNotFinite;
  }
  if (cable.axial_stiffness_n != cable.axial_stiffness_n) return Status::kNotFinite;  // NaN; +inf is allowed
  if (!(end.span_m > T(0))) return Status::kSpanNotPositive;
  if (!(cable.weight_per_length_n_per_m > T(0))) return Status::kWeightNotPositive;
  if (!(cable.axial_stiffness_n > T(0))) return Status::kStiffnessNotPositive;
  return Status::kOk;
}

template <typename T>
T Compliance(const CableProperties<T>& cable) {
  return T(1) / cable.axial_stiffness_n;  // 0 for +inf
}

// Tolerances on the residuals of xb and zb: both are computed from sums of same-signed terms (profile.h), so
// their rounding error is a few ulps of X and of |Z| + chord.
template <typename T>
void Tolerances(const PlaneEndpoint<T>& end, T tolerance[2]) {
  const T eps = std::numeric_limits<T>::epsilon();
  tolerance[0] = T(4) * eps * end.span_m;
  tolerance[1] = T(4) * eps * (Abs(end.height_m) + end.span_m);
}

// |(a, b)|: the plain formula, unless a^2 + b^2 under- or overflows (forces near the ends of the exponent
// range, found by tests/fuzz/catenary_fuzz.cc); then scaled, so that the result is never below max(|a|, |b|).
template <typename T>
T Magnitude(T a, T b) {
  using M = cable::ScalarMath<T>;
  const T big = Abs(a) > Abs(b) ? Abs(a) : Abs(b);
  const T plain = M::Sqrt(a * a + b * b);
  if (plain >= big && M::IsFinite(plain)) return plain;
  if (!(big > T(0)) || !M::IsFinite(big)) return plain;
  const T ra = a / big, rb = b / big;
  return big * M::Sqrt(ra * ra + rb * rb);
}

template <typename T>
CatenarySolution<T> MakeSolution(T h, T v_lower, bool lower_is_a, T l0, T w, int iterations) {
  const T vb = lower_is_a ? v_lower + w * l0 : v_lower;
  CatenarySolution<T> s;
  s.horizontal_force_n = h;
  s.vertical_force_b_n = -vb;
  s.vertical_force_a_n = lower_is_a ? v_lower : v_lower - w * l0;
  s.unstrained_length_m = l0;
  s.tension_b_n = Magnitude(h, vb);
  s.tension_a_n = Magnitude(h, s.vertical_force_a_n);
  s.iterations = iterations;
  return s;
}

template <typename T>
bool AllFinite(const CatenarySolution<T>& s) {
  using M = cable::ScalarMath<T>;
  return M::IsFinite(s.horizontal_force_n) && M::IsFinite(s.vertical_force_a_n) && M::IsFinite(s.vertical_force_b_n) &&
         M::IsFinite(s.unstrained_length_m) && s.horizontal_force_n > T(0) && s.unstrained_length_m > T(0);
}

}  // namespace internal

// Forward: the cable of unstrained length L0 between A and B -> H and the end forces.
// warm_start (optional): a previous solution of a nearby problem (its H and FBz are the starting point).
template <typename T>
Status SolveForward(const PlaneEndpoint<T>& end, T unstrained_length_m, const CableProperties<T>& cable,
                    const CatenarySolution<T>* warm_start, CatenarySolution<T>* out) {
  using M = cable::ScalarMath<T>;
  if (out == nullptr) return Status::kNullOutput;
  if (Status s = internal::ValidateCommon(end, cable); s != Status::kOk) return s;
  if (!M::IsFinite(unstrained_length_m)) return Status::kNotFinite;
  if (!(unstrained_length_m > T(0))) return Status::kLengthNotPositive;
  const T w = cable.weight_per_length_n_per_m;
  const T compliance = internal::Compliance(cable);
  const T l0 = unstrained_length_m;
  const T chord = M::Sqrt(end.span_m * end.span_m + end.height_m * end.height_m);
  if (compliance == T(0) && !(l0 > chord)) return Status::kNoSolution;  // an inextensible cable cannot stretch

  T h, vb;
  if (warm_start != nullptr && warm_start->horizontal_force_n > T(0) && M::IsFinite(warm_start->horizontal_force_n) &&
      M::IsFinite(warm_start->vertical_force_b_n)) {
    h = warm_start->horizontal_force_n;
    vb = -warm_start->vertical_force_b_n;
  } else {
    internal::ForwardInitialGuess(end.span_m, end.height_m, l0, w, compliance, &h, &vb);
  }
  // The unknown is the vertical force at the lower end (profile.h); Vb is the default.
  const bool lower_is_a = end.height_m > T(0);
  const T weight = w * l0;
  T v_lower = lower_is_a ? vb - weight : vb;
  auto eval = [&](T x1, T v, internal::Residual<T>* r) {
    const T va = lower_is_a ? v : v - weight;
    const T vb_of_v = lower_is_a ? v + weight : v;
    const Profile<T> p = EvaluateProfile(x1, va, vb_of_v, l0, w, compliance);
    r->r[0] = p.span_m - end.span_m;
    r->r[1] = p.height_m - end.height_m;
    r->j[0][0] = p.dspan_dh;
    r->j[0][1] = p.dspan_dvb;
    r->j[1][0] = p.dheight_dh;
    r->j[1][1] = p.dheight_dvb;
    r->objective = p.energy - x1 * end.span_m - vb_of_v * end.height_m;
    r->objective_scale = internal::Abs(p.energy) + x1 * end.span_m + internal::Abs(vb_of_v * end.height_m);
    r->finite = M::IsFinite(r->r[0]) && M::IsFinite(r->r[1]) && M::IsFinite(r->objective);
  };
  T tolerance[2];
  internal::Tolerances(end, tolerance);
  int iterations = 0;
  if (Status s = internal::DampedNewton<T>(internal::Variant::kConvex, eval, tolerance, kMaxIterations, &h, &v_lower,
                                           &iterations);
      s != Status::kOk) {
    // A warm start far from the answer can be worse than the cold estimate: retry from that once.
    if (warm_start == nullptr) return s;
    return SolveForward<T>(end, unstrained_length_m, cable, nullptr, out);
  }
  const CatenarySolution<T> solution = internal::MakeSolution(h, v_lower, lower_is_a, l0, w, iterations);
  if (!internal::AllFinite(solution)) return Status::kNotConverged;
  *out = solution;
  return Status::kOk;
}

// Inverse: the cable between A and B whose horizontal force is H -> L0 and the end forces.
template <typename T>
Status SolveInverse(const PlaneEndpoint<T>& end, T horizontal_force_n, const CableProperties<T>& cable,
                    const CatenarySolution<T>* warm_start, CatenarySolution<T>* out) {
  using M = cable::ScalarMath<T>;
  if (out == nullptr) return Status::kNullOutput;
  if (Status s = internal::ValidateCommon(end, cable); s != Status::kOk) return s;
  if (!M::IsFinite(horizontal_force_n)) return Status::kNotFinite;
  if (!(horizontal_force_n > T(0))) return Status::kHorizontalForceNotPositive;
  const T w = cable.weight_per_length_n_per_m;
  const T compliance = internal::Compliance(cable);
  const T h = horizontal_force_n;
  // Every H > 0 has a solution, but a sag parameter w X / H beyond 600 means an L0 of order exp(300) X.
  if (w * end.span_m > T(600) * h) return Status::kNoSolution;

  T l0, vb;
  if (warm_start != nullptr && warm_start->unstrained_length_m > T(0) && M::IsFinite(warm_start->unstrained_length_m) &&
      M::IsFinite(warm_start->vertical_force_b_n)) {
    l0 = warm_start->unstrained_length_m;
    vb = -warm_start->vertical_force_b_n;
  } else {
    T sb;
    internal::InextensibleShape(end.span_m, end.height_m, h, w, &sb, &l0);
    vb = h * sb;
    // The stretch shortens the unstrained length: L0 (1 + T / EA) ~ the inextensible length.
    l0 = l0 / (T(1) + M::Sqrt(h * h + vb * vb) * compliance);
  }
  const bool lower_is_a = end.height_m > T(0);
  T v_lower = lower_is_a ? vb - w * l0 : vb;
  auto eval = [&](T x1, T v, internal::Residual<T>* r) {
    const T va = lower_is_a ? v : v - w * x1;
    const T vb_of_v = lower_is_a ? v + w * x1 : v;
    const Profile<T> p = EvaluateProfile(h, va, vb_of_v, x1, w, compliance);
    r->r[0] = p.span_m - end.span_m;
    r->r[1] = p.height_m - end.height_m;
    // At fixed Va, lengthening the cable raises Vb by w per metre.
    const T dspan_dl0 = lower_is_a ? p.dspan_dl0 + w * p.dspan_dvb : p.dspan_dl0;
    const T dheight_dl0 = lower_is_a ? p.dheight_dl0 + w * p.dheight_dvb : p.dheight_dl0;
    r->j[0][0] = x1 * dspan_dl0;
    r->j[0][1] = p.dspan_dvb;
    r->j[1][0] = x1 * dheight_dl0;
    r->j[1][1] = p.dheight_dvb;
    r->finite = M::IsFinite(r->r[0]) && M::IsFinite(r->r[1]);
  };
  T tolerance[2];
  internal::Tolerances(end, tolerance);
  int iterations = 0;
  if (Status s = internal::DampedNewton<T>(internal::Variant::kLogFirst, eval, tolerance, kMaxIterations, &l0, &v_lower,
                                           &iterations);
      s != Status::kOk) {
    // A warm start far from the answer can be worse than the cold estimate: retry from that once.
    if (warm_start == nullptr) return s;
    return SolveInverse<T>(end, horizontal_force_n, cable, nullptr, out);
  }
  const CatenarySolution<T> solution = internal::MakeSolution(h, v_lower, lower_is_a, l0, w, iterations);
  if (!internal::AllFinite(solution)) return Status::kNotConverged;
  *out = solution;
  return Status::kOk;
}

// The stiffness of the end B of a solved cable (for the platform statics' Jacobian).
template <typename T>
EndStiffness<T> ComputeEndStiffness(const CatenarySolution<T>& s, const CableProperties<T>& cable) {
  const Profile<T> p =
      EvaluateProfile(s.horizontal_force_n, s.vertical_force_a_n, -s.vertical_force_b_n, s.unstrained_length_m,
                      cable.weight_per_length_n_per_m, internal::Compliance(cable));
  const T det = p.dspan_dh * p.dheight_dvb - p.dspan_dvb * p.dheight_dh;
  EndStiffness<T> k;
  k.dh_dspan = p.dheight_dvb / det;
  k.dh_dheight = -p.dspan_dvb / det;
  // FBz = -tau_bz
  k.dfbz_dspan = p.dheight_dh / det;
  k.dfbz_dheight = -p.dspan_dh / det;
  return k;
}

}  // namespace cdpr::catenary
