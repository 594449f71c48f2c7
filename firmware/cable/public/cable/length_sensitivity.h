// How the unstrained length (31) of papers/000 changes with the horizontal force at a fixed cable end B:
// the derivative dL0/dtbx in closed form, and the change L0(tbx_to) - L0(tbx_from) by the midpoint rule
// with an estimate of its truncation error. The winch's feedback-tension correction (L0 at the used tbx
// minus L0 at the planned tbx, both through the estimated B) takes one such evaluation per control cycle
// instead of two Evaluate calls, and computes the small difference directly instead of subtracting two
// lengths of tens of metres in float.
//
// With the sag terms of sag_terms.h at tbx (h, sigma, S, C, k, q), u = 1 / tbx, strain s = tbx / EA0 and
// D = h dsigma/dh = C - sigma (a series for h < 1: C - sigma cancels), using q^2 - k^2 = C^2 - S^2 = 1:
//   d/dtbx [xb q sigma]                             = -xb D u / q
//   d/dtbx [s (xb/2)(1 + (1 + 2k^2) C sigma)]       =  s u xb (q^2 - C D)
//   d/dtbx [s^2 xb q sigma P], P = q^2 + S^2 (1 + 4k^2) / 3
//                                                   =  s^2 u xb [P (2 q sigma - D / q)
//                                                        + 2 q k^2 D + (2/3) q S^2 (4 k^2 D - C (1 + 4k^2))]
// and the largest tension along the cable is tbx cosh(m + h) or tbx cosh(m - h), i.e. tbx (q C + |k| S).
#pragma once

#include <limits>

#include "cable/cable_types.h"
#include "cable/catenary.h"
#include "cable/sag_terms.h"
#include "cable/scalar_math.h"
#include "cable/status.h"
#include "cable/validate.h"

namespace cdpr::cable {

template <typename T>
struct LengthSensitivity {
  T length_per_force_m_per_n;  // dL0/dtbx at fixed B (negative: a tighter cable is shorter)
  T nu;                        // w xb / tbx (21)
  T eta;                       // max tension / EA0 (36)
};

namespace internal {

// D(h) = h dsigma/dh = sum_{n>=1} 2n h^(2n) / (2n+1)! = (h^2 / 3)(1 + h^2/10 (1 + h^2/28 (1 + ...))): the
// ratio of consecutive terms is h^2 / (2n (2n + 3)). Float: as many terms as SinhcSeries below h = 1.
template <typename T, int Terms>
constexpr T SinhcSlopeSeries(T h) {
  const T h2 = h * h;
  T sum = T(1);
  for (int n = Terms - 1; n >= 1; --n) {
    sum = T(1) + sum * h2 * (T(1) / T((2 * n) * (2 * n + 3)));
  }
  return h2 * (T(1) / T(3)) * sum;
}

template <typename T>
[[gnu::always_inline]] inline T SinhcSlope(const SagTerms<T>& t) {
  if (!(t.half_nu < T(1))) return t.cosh_half_nu - t.sinhc_half_nu;  // no cancellation from h = 1 on
  if constexpr (kSinglePrecision<T>) {
    return t.half_nu < T(0.125) ? SinhcSlopeSeries<T, 4>(t.half_nu) : SinhcSlopeSeries<T, 6>(t.half_nu);
  } else {
    return SinhcSlopeSeries<T, 12>(t.half_nu);
  }
}

// dL0/dtbx and eta at a tbx whose inputs passed ValidateShapeInputs (nu = w xb / tbx, u = 1 / tbx).
template <typename T>
LengthSensitivity<T> LengthSensitivityOfValid(T horizontal_force_n, T u, T nu, const PlaneEndpoint<T>& end,
                                              const CableProperties<T>& cable, SeriesOrder order) {
  const SagTerms<T> t = ComputeSagTerms(T(0.5) * nu, end.height_m / end.span_m);
  const T d = SinhcSlope(t);
  const T inv_q = T(1) / t.cosh_midspan;
  const T k2 = t.midspan_slope * t.midspan_slope;
  const T q2 = T(1) + k2;
  const T xb_u = end.span_m * u;
  const T strain = horizontal_force_n / cable.axial_stiffness_n;

  T slope = -xb_u * d * inv_q;
  if (order != SeriesOrder::kMassOnly) {
    slope = slope - strain * xb_u * (q2 - t.cosh_half_nu * d);
  }
  if (order == SeriesOrder::kThirdOrder) {
    // q sigma P' / u = 2 q k^2 D + (2/3) q S^2 (4 k^2 D - C (1 + 4k^2)), with sigma h = S.
    const T q = t.cosh_midspan;
    const T s2 = t.sinh_half_nu * t.sinh_half_nu;
    const T four_k2 = T(4) * k2;
    const T one_four_k2 = T(1) + four_k2;
    const T p = q2 + s2 * one_four_k2 * (T(1) / T(3));
    const T q_sigma_p_slope = q * (T(2) * k2 * d + T(2) / T(3) * s2 * (four_k2 * d - t.cosh_half_nu * one_four_k2));
    slope = slope + strain * strain * xb_u * (p * (T(2) * q * t.sinhc_half_nu - d * inv_q) + q_sigma_p_slope);
  }
  const T abs_k = t.midspan_slope < T(0) ? -t.midspan_slope : t.midspan_slope;
  const T eta = strain * (t.cosh_midspan * t.cosh_half_nu + abs_k * t.sinh_half_nu);
  return LengthSensitivity<T>{slope, nu, eta};
}

}  // namespace internal

// dL0/dtbx of (31) at `order` at fixed B, with nu and eta at tbx. The same input checks and statuses as
// Evaluate (kStrainTooLarge when eta >= 1); writes `out` only on kOk.
template <typename T>
Status EvaluateLengthSensitivity(T horizontal_force_n, const PlaneEndpoint<T>& end, const CableProperties<T>& cable,
                                 SeriesOrder order, LengthSensitivity<T>* out) {
  if (out == nullptr) return Status::kNullOutput;
  if (!IsValidOrder(order)) return Status::kInvalidOrder;
  T nu = T(0);
  if (Status s = ValidateShapeInputs(horizontal_force_n, end, cable, &nu); s != Status::kOk) return s;
  const LengthSensitivity<T> r =
      internal::LengthSensitivityOfValid(horizontal_force_n, T(1) / horizontal_force_n, nu, end, cable, order);
  if (!AllFiniteFast(r.length_per_force_m_per_n, r.eta)) return Status::kOverflow;
  if (!(r.eta < T(1))) return Status::kStrainTooLarge;
  *out = r;
  return Status::kOk;
}

template <typename T>
struct LengthChange {
  T change_m;          // L0(to) - L0(from) at fixed B
  T error_estimate_m;  // bound on the midpoint rule's truncation error (>= 0; infinity above nu = 1)
};

// L0(to_tbx) - L0(from_tbx) of (31) at `order` through the same B, as dL0/dtbx at the midpoint times the
// difference. The rule is exact to second order; its leading error is L0''' (to - from)^3 / 24, and from
// L0 ~ xb q (1 + h^2 / 6) that is xb nu^2 r^3 / (24 q) with r = (to - from) / tbx_mid. `error_estimate_m`
// is twice xb nu^2 |r|^3 / 24 for nu <= 1 and infinity above (length_sensitivity_test checks that it bounds
// the truncation error): a caller that needs more accuracy than it promises subtracts two Evaluate lengths.
// Statuses as Evaluate's at the slacker of the two forces (non-finite, not positive, too slack) and at the
// midpoint; kStrainTooLarge also when eta at the midpoint scaled to the larger force reaches 1 (tension
// along a catenary through fixed ends grows at most in proportion to tbx). Writes `out` only on kOk.
template <typename T>
Status UnstrainedLengthChange(T from_tbx_n, T to_tbx_n, const PlaneEndpoint<T>& end, const CableProperties<T>& cable,
                              SeriesOrder order, LengthChange<T>* out) {
  if (out == nullptr) return Status::kNullOutput;
  if (!IsValidOrder(order)) return Status::kInvalidOrder;
  const T lower = from_tbx_n < to_tbx_n ? from_tbx_n : to_tbx_n;
  const T upper = from_tbx_n < to_tbx_n ? to_tbx_n : from_tbx_n;
  // ValidateShapeInputs at the slacker force, both forces finite, without its nu (the midpoint's is used).
  const bool plausible = AllFiniteFast(from_tbx_n, to_tbx_n, end.span_m, end.height_m, cable.weight_per_length_n_per_m,
                                       cable.axial_stiffness_n) &&
                         lower > T(0) && end.span_m > T(0) && cable.weight_per_length_n_per_m > T(0) &&
                         cable.axial_stiffness_n > T(0);
  if (!plausible) {
    return AllFinite(from_tbx_n, to_tbx_n) ? internal::ClassifyShapeInputs(lower, end, cable) : Status::kNotFinite;
  }
  if (cable.weight_per_length_n_per_m * end.span_m > kMaxNu<T> * lower) return Status::kTooSlack;
  // The midpoint is finite and at least the lower force: it passes every check the lower one passed.
  const T mid = T(0.5) * (from_tbx_n + to_tbx_n);
  const T u = T(1) / mid;
  const LengthSensitivity<T> at_mid =
      internal::LengthSensitivityOfValid(mid, u, cable.weight_per_length_n_per_m * end.span_m * u, end, cable, order);
  const T delta = to_tbx_n - from_tbx_n;
  const T change = at_mid.length_per_force_m_per_n * delta;
  // An infinite slope makes the change infinite, or NaN for delta = 0: one test for both.
  if (!AllFiniteFast(change, at_mid.eta)) return Status::kOverflow;
  if (!(at_mid.eta * upper < mid)) return Status::kStrainTooLarge;
  const T r = delta * u;
  const T abs_r = r < T(0) ? -r : r;
  // The leading term's h^2 / 6 stands for sigma - 1 only while h = nu / 2 is small: beyond nu = 1 no
  // estimate is given (infinity), and a caller with any tolerance takes the exact difference.
  const T estimate = at_mid.nu <= T(1) ? end.span_m * at_mid.nu * at_mid.nu * abs_r * abs_r * abs_r * (T(1) / T(12))
                                       : std::numeric_limits<T>::infinity();
  *out = LengthChange<T>{change, estimate};
  return Status::kOk;
}

}  // namespace cdpr::cable
