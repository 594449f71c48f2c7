// Where the end B of an elastic catenary lies, and how it moves, given the forces: papers/000 (1a), (1b) at
// s = 0 (x = z = 0), solved for (xb, zb). With H = tau_bx, Vb = tau_bz, Va = Vb - w L0 (the vertical tension
// component at A, along s), the slopes sb = Vb / H, sa = Va / H, qX = sqrt(1 + sX^2), lambda = w L0 / H:
//   xb = H L0 / EA + (H / w) (asinh sb - asinh sa)           (1a)
//   zb = L0 (Vb + Va) / (2 EA) + (tau_b - tau_a) / w          (1b), (2), (3)
// Written without cancellation: asinh sb - asinh sa = asinh(d), d = sb qa - sa qb = lambda g, and
// tau_b - tau_a = w L0 (Vb + Va) / (tau_a + tau_b), so
//   xb = L0 [H / EA + g asinh(d) / d],   zb = L0 (sb + sa) [H / (2 EA) + 1 / (qa + qb)].
// The partial derivatives are exact too (the flexibility matrix of the cable end is symmetric).
#pragma once

#include <limits>

#include "cable/scalar_math.h"

namespace cdpr::catenary {

template <typename T>
struct Profile {
  T span_m;       // xb
  T height_m;     // zb
  T dspan_dh;     // d xb / d H   (at fixed Vb, L0)
  T dspan_dvb;    // d xb / d Vb
  T dheight_dh;   // d zb / d H
  T dheight_dvb;  // d zb / d Vb
  T dspan_dl0;    // d xb / d L0  (at fixed H, Vb: length paid out at A)
  T dheight_dl0;  // d zb / d L0
  // Complementary energy Phi(H, Vb) = integral over s of [tau + tau^2 / (2 EA)] ds, whose gradient is
  // (xb, zb) and whose Hessian is the (symmetric positive definite) flexibility above: Phi - H X - Vb Z is
  // strictly convex in (H, Vb), and the forward solve minimises it.
  T energy;
};

namespace internal {

template <typename T>
T Abs(T x) {
  return x < T(0) ? -x : x;
}

// 1 - asinh(d) / d and asinh(d) / d, both accurate for small |d| (Taylor series, error below 1e-21 there).
template <typename T>
void AsinhRatio(T d, T* ratio, T* one_minus_ratio) {
  const T ad = Abs(d);
  if (ad < T(2e-2)) {
    const T d2 = d * d;
    // d^2/6 - 3 d^4/40 + 5 d^6/112 - 35 d^8/1152 + 63 d^10/2816 - 231 d^12/13312
    const T s =
        d2 * (T(1) / T(6) +
              d2 * (T(-3) / T(40) + d2 * (T(5) / T(112) + d2 * (T(-35) / T(1152) +
                                                                d2 * (T(63) / T(2816) + d2 * (T(-231) / T(13312)))))));
    *one_minus_ratio = s;
    *ratio = T(1) - s;
    return;
  }
  const T r = cable::ScalarMath<T>::Asinh(d) / d;
  *ratio = r;
  *one_minus_ratio = T(1) - r;
}

}  // namespace internal

// compliance_per_n = 1 / EA (0 for an inextensible cable). Requires H > 0, w > 0, L0 > 0.
// Both end forces are passed, Va = Vb - w L0 up to rounding: the solvers keep the one at the LOWER end as
// their unknown (it is the smaller in magnitude, since tension grows with height) and form the other from
// it, so that a cable nearly horizontal at its lower end (Va ~ 0 while Vb ~ w L0) keeps the small slope's
// relative accuracy.
template <typename T>
Profile<T> EvaluateProfile(T horizontal_force_n, T vertical_force_a_n, T vertical_force_b_n, T unstrained_length_m,
                           T weight_per_length_n_per_m, T compliance_per_n) {
  using M = cable::ScalarMath<T>;
  const T h = horizontal_force_n;
  const T l0 = unstrained_length_m;
  const T lambda = weight_per_length_n_per_m * l0 / h;
  const T sb = vertical_force_b_n / h;
  const T sa = vertical_force_a_n / h;
  const T qb = M::Sqrt(T(1) + sb * sb);
  const T qa = M::Sqrt(T(1) + sa * sa);
  // g = d / lambda: with sa, sb of one sign, d = (sb^2 - sa^2) / (sb qa + sa qb) = lambda (sa + sb) / (...);
  // otherwise both terms of sb qa - sa qb are >= 0.
  const T g = sa * sb > T(0) ? (sa + sb) / (sb * qa + sa * qb) : (sb * qa - sa * qb) / lambda;
  const T d = lambda * g;
  T ratio, one_minus_ratio;
  internal::AsinhRatio(d, &ratio, &one_minus_ratio);
  const T stretch = h * compliance_per_n;  // H / EA
  const T qq = qa * qb;
  const T sum_q = qa + qb;
  const T elastic = l0 * compliance_per_n;  // L0 / EA
  const T l0_over_h = l0 / h;
  Profile<T> p;
  p.span_m = l0 * (stretch + g * ratio);
  p.height_m = l0 * (sa + sb) * (T(0.5) * stretch + T(1) / sum_q);
  // d xb / dH = L0/EA + (L0/H) g [(qa qb - 1) / (qa qb) - (1 - asinh(d)/d)], qa qb - 1 without cancellation.
  const T qq_minus_one = (sa * sa + sb * sb + sa * sa * sb * sb) / (qq + T(1));
  p.dspan_dh = elastic + l0_over_h * g * (qq_minus_one / qq - one_minus_ratio);
  p.dspan_dvb = -l0_over_h * (sa + sb) / (qq * sum_q);
  p.dheight_dh = p.dspan_dvb;
  p.dheight_dvb = elastic + l0_over_h * g / qq;
  p.dspan_dl0 = stretch + T(1) / qa;
  p.dheight_dl0 = sa * (stretch + T(1) / qa);
  // integral of tau ds = [V tau + H^2 asinh(V / H)] / (2 w) from Va to Vb, without cancellation:
  //   Vb tau_b - Va tau_a = W (Vb + Va) (H^2 + Vb^2 + Va^2) / (Vb tau_b + Va tau_a) when Va, Vb have one sign.
  const T vb = vertical_force_b_n;
  const T va = vertical_force_a_n;
  const T tau_b = h * qb, tau_a = h * qa;
  const T end_terms = sa * sb > T(0) ? T(0.5) * l0 * (vb + va) * (h * h + vb * vb + va * va) / (vb * tau_b + va * tau_a)
                                     : (vb * tau_b - va * tau_a) / (T(2) * weight_per_length_n_per_m);
  const T tension_integral = end_terms + T(0.5) * h * l0 * g * ratio;
  const T square_integral = l0 * (h * h + (vb * vb + vb * va + va * va) / T(3));
  p.energy = tension_integral + T(0.5) * compliance_per_n * square_integral;
  return p;
}

}  // namespace cdpr::catenary
