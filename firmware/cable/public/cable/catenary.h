// The closed-form hefty-cable model of papers/000 (Nguyen, Gouttefarde, Company, Pierrot, IROS 2013) for one
// cable, evaluated every control cycle: C1 (15), tan(beta) at B (17) and at A, the unstrained length series
// (31) to order 1, 2 or 3, the validity figures nu (21, 35) and eta (36), the linearized relation (20), the
// massless (chord) and elastic-only (32) lengths, and the maximum tension along the cable (papers/001 (9)).
//
// Precision promised in float over xb in [0.1, 30] m, zb in [-15, 15] m, tbx in [10, 20000] N for steel
// cables like CoGiRo's and the camera robot's (firmware/cable/cable_accuracy_test.cc checks it on 100000+ points):
//   |L0 - L0_exact_formula| <= 4 um + 2e-7 L0,  |tan(beta) error| <= 2e-6 (1 + |tan(beta)|).
// No heap, no exceptions; every entry returns a Status and writes its output only on kOk.
#pragma once

#include "cable/cable_types.h"
#include "cable/sag_terms.h"
#include "cable/scalar_math.h"
#include "cable/status.h"
#include "cable/validate.h"

namespace cdpr::cable {

template <typename T>
struct EndSlopes {
  T tan_beta_b;  // dz/dx at B = tbz / tbx (17)
  T tan_beta_a;  // dz/dx at A, leaving A towards B
};

// Everything the winch needs from one cable per control cycle.
template <typename T>
struct CableEvaluation {
  T unstrained_length_m;  // L0 (31) at the requested order
  T tan_beta_b;           // (17)
  T tan_beta_a;
  T vertical_force_b_n;  // tbz = tbx tan(beta) (17)
  T tension_b_n;         // |tau_b| (3)
  T max_tension_n;       // largest tension along the cable (at the end with the steeper tangent)
  T nu;                  // w xb / tbx (21); the linearization (20) asks nu << 1
  T eta;                 // max_tension / EA0 (36); the shape (9) asks eta << 1
};

// tan(beta) at both ends from the sag terms: sinh(m + h) and sinh(m - h) expanded. One of the two sums has
// terms of opposite sign when the cable is near-horizontal at that end; that one is taken from the product
// identity tan_b tan_a = sinh^2(m) - sinh^2(h) = (k - S)(k + S), which has no cancellation beyond k - S.
template <typename T>
EndSlopes<T> SlopesFromSagTerms(const SagTerms<T>& t) {
  const T kc = t.midspan_slope * t.cosh_half_nu;
  const T qs = t.cosh_midspan * t.sinh_half_nu;
  const T product = (t.midspan_slope - t.sinh_half_nu) * (t.midspan_slope + t.sinh_half_nu);
  EndSlopes<T> slopes{};
  if (t.midspan_slope >= T(0)) {
    slopes.tan_beta_b = kc + qs;
    slopes.tan_beta_a = slopes.tan_beta_b > T(0) ? product / slopes.tan_beta_b : kc - qs;
  } else {
    slopes.tan_beta_a = kc - qs;
    slopes.tan_beta_b = product / slopes.tan_beta_a;  // tan_beta_a < 0 here
  }
  return slopes;
}

// (31) rewritten in the sag terms (docs/cable_model_numerics.md, section 3); strain = tbx / EA0:
//   L0 = xb q sigma                                       order 1: integral of cosh(u)
//      - strain   (xb / 2) [1 + (1 + 2k^2) C sigma]       order 2: integral of cosh^2(u)
//      + strain^2 xb q sigma [q^2 + S^2 (1 + 4k^2) / 3]    order 3: integral of cosh^3(u)
template <typename T>
T UnstrainedLengthFromSagTerms(const SagTerms<T>& t, T span_m, T strain, SeriesOrder order) {
  const T k2 = t.midspan_slope * t.midspan_slope;
  const T first = span_m * t.cosh_midspan * t.sinhc_half_nu;
  if (order == SeriesOrder::kMassOnly) return first;
  const T second = strain * T(0.5) * span_m * (T(1) + (T(1) + T(2) * k2) * t.cosh_half_nu * t.sinhc_half_nu);
  if (order == SeriesOrder::kMassAndElastic) return first - second;
  const T q2 = T(1) + k2;
  const T third = strain * strain * first * (q2 + t.sinh_half_nu * t.sinh_half_nu * (T(1) + T(4) * k2) * (T(1) / T(3)));
  return first - second + third;
}

constexpr bool IsValidOrder(SeriesOrder order) {
  return order == SeriesOrder::kMassOnly || order == SeriesOrder::kMassAndElastic || order == SeriesOrder::kThirdOrder;
}

// The per-cycle evaluation: L0 at `order`, both slopes, forces, nu and eta, from tbx and B.
template <typename T>
Status Evaluate(T horizontal_force_n, const PlaneEndpoint<T>& end, const CableProperties<T>& cable, SeriesOrder order,
                CableEvaluation<T>* out) {
  using M = ScalarMath<T>;
  if (out == nullptr) return Status::kNullOutput;
  if (!IsValidOrder(order)) return Status::kInvalidOrder;
  T nu = T(0);
  if (Status s = ValidateShapeInputs(horizontal_force_n, end, cable, &nu); s != Status::kOk) return s;
  const SagTerms<T> terms = ComputeSagTerms(T(0.5) * nu, end.height_m / end.span_m);
  const EndSlopes<T> slopes = SlopesFromSagTerms(terms);
  CableEvaluation<T> e{};
  e.unstrained_length_m =
      UnstrainedLengthFromSagTerms(terms, end.span_m, horizontal_force_n / cable.axial_stiffness_n, order);
  e.tan_beta_b = slopes.tan_beta_b;
  e.tan_beta_a = slopes.tan_beta_a;
  e.vertical_force_b_n = horizontal_force_n * slopes.tan_beta_b;
  e.tension_b_n = horizontal_force_n * M::Sqrt(T(1) + slopes.tan_beta_b * slopes.tan_beta_b);
  const T steeper = slopes.tan_beta_b * slopes.tan_beta_b > slopes.tan_beta_a * slopes.tan_beta_a ? slopes.tan_beta_b
                                                                                                  : slopes.tan_beta_a;
  e.max_tension_n =
      steeper == slopes.tan_beta_b ? e.tension_b_n : horizontal_force_n * M::Sqrt(T(1) + steeper * steeper);
  e.nu = nu;
  e.eta = e.max_tension_n / cable.axial_stiffness_n;
  // Catches an overflowing zb / xb (a near-vertical cable) and any intermediate overflow.
  if (!AllFiniteFast(e.unstrained_length_m, e.tan_beta_a, e.tan_beta_b, e.vertical_force_b_n, e.max_tension_n)) {
    return Status::kOverflow;
  }
  // R = tension / EA0 along the cable and (30) expands 1 / (1 + R): beyond R = 1 the series means nothing.
  if (!(e.eta < T(1))) return Status::kStrainTooLarge;
  // Below eta = 1 the series stays positive; only a sub-normal span can still round it to zero.
  if (!(e.unstrained_length_m > T(0))) return Status::kOverflow;
  *out = e;
  return Status::kOk;
}

// L0 alone (31), order 1..3.
template <typename T>
Status UnstrainedLength(T horizontal_force_n, const PlaneEndpoint<T>& end, const CableProperties<T>& cable,
                        SeriesOrder order, T* length_m) {
  if (length_m == nullptr) return Status::kNullOutput;
  CableEvaluation<T> e;
  const Status s = Evaluate(horizontal_force_n, end, cable, order, &e);
  if (s == Status::kOk) *length_m = e.unstrained_length_m;
  return s;
}

// tan(beta) at B (17) and at A.
template <typename T>
Status Slopes(T horizontal_force_n, const PlaneEndpoint<T>& end, T weight_per_length_n_per_m, EndSlopes<T>* out) {
  using M = ScalarMath<T>;
  if (out == nullptr) return Status::kNullOutput;
  T nu = T(0);
  // EA does not enter the inextensible shape; 1 stands in so the shared check applies.
  if (Status s = ValidateShapeInputs(horizontal_force_n, end, CableProperties<T>{weight_per_length_n_per_m, T(1)}, &nu);
      s != Status::kOk) {
    return s;
  }
  const T height_over_span = end.height_m / end.span_m;
  if (!M::IsFinite(height_over_span)) return Status::kOverflow;
  const EndSlopes<T> slopes = SlopesFromSagTerms(ComputeSagTerms(T(0.5) * nu, height_over_span));
  if (!AllFinite(slopes.tan_beta_a, slopes.tan_beta_b)) return Status::kOverflow;
  *out = slopes;
  return Status::kOk;
}

// C1 (15) as asinh(k) - h: (15) is ln((sqrt(a^2 + s^2) + a) / s) - h with a = mu zb, s = 2 sinh(h), i.e.
// asinh(a / s) - h, and a / s = k. asinh(|k|) = log1p(|k| + k^2 / (1 + q)) keeps small k accurate.
template <typename T>
Status IntegrationConstantC1(T horizontal_force_n, const PlaneEndpoint<T>& end, T weight_per_length_n_per_m, T* c1) {
  using M = ScalarMath<T>;
  if (c1 == nullptr) return Status::kNullOutput;
  T nu = T(0);
  if (Status s = ValidateShapeInputs(horizontal_force_n, end, CableProperties<T>{weight_per_length_n_per_m, T(1)}, &nu);
      s != Status::kOk) {
    return s;
  }
  const T height_over_span = end.height_m / end.span_m;
  if (!M::IsFinite(height_over_span)) return Status::kOverflow;
  const SagTerms<T> t = ComputeSagTerms(T(0.5) * nu, height_over_span);
  const T abs_k = t.midspan_slope < T(0) ? -t.midspan_slope : t.midspan_slope;
  const T asinh_abs_k = M::Log1p(abs_k + abs_k * abs_k / (T(1) + t.cosh_midspan));
  const T value = (t.midspan_slope < T(0) ? -asinh_abs_k : asinh_abs_k) - t.half_nu;
  if (!M::IsFinite(value)) return Status::kOverflow;
  *c1 = value;
  return Status::kOk;
}

// Massless model: L0 = ||AB||, the chord.
template <typename T>
Status MasslessLength(const PlaneEndpoint<T>& end, T* length_m) {
  if (length_m == nullptr) return Status::kNullOutput;
  if (Status s = ValidateEndpoint(end); s != Status::kOk) return s;
  // Scaled by the larger leg so that neither squaring underflows (tiny spans) nor overflows.
  const T abs_height = end.height_m < T(0) ? -end.height_m : end.height_m;
  const T larger = end.span_m > abs_height ? end.span_m : abs_height;
  const T ratio = (end.span_m > abs_height ? abs_height : end.span_m) / larger;
  const T chord = larger * ScalarMath<T>::Sqrt(T(1) + ratio * ratio);
  if (!ScalarMath<T>::IsFinite(chord)) return Status::kOverflow;
  *length_m = chord;
  return Status::kOk;
}

// Elastic-only model (32): L0 = chord / (1 + tau / EA0), tau the massless-model tension of this cable.
template <typename T>
Status ElasticOnlyLength(const PlaneEndpoint<T>& end, T massless_tension_n, T axial_stiffness_n, T* length_m) {
  if (length_m == nullptr) return Status::kNullOutput;
  if (!AllFinite(massless_tension_n, axial_stiffness_n)) return Status::kNotFinite;
  T chord;
  if (Status s = MasslessLength(end, &chord); s != Status::kOk) return s;
  if (!(massless_tension_n > T(0))) return Status::kTensionNotPositive;
  if (!(axial_stiffness_n > T(0))) return Status::kStiffnessNotPositive;
  const T strain = massless_tension_n / axial_stiffness_n;
  if (!(strain < T(1))) return Status::kStrainTooLarge;  // a steel cable breaks long before
  const T value = chord / (T(1) + strain);
  if (!(value > T(0))) return Status::kOverflow;  // underflow of a sub-normal chord
  *length_m = value;
  return Status::kOk;
}

// Linearized relation (20): tbz = tan(beta0) tbx + w L / 2, tan(beta0) = zb / xb, L = ||AB||.
template <typename T>
Status LinearizedVerticalForce(T horizontal_force_n, const PlaneEndpoint<T>& end, T weight_per_length_n_per_m,
                               T* vertical_force_b_n) {
  if (vertical_force_b_n == nullptr) return Status::kNullOutput;
  if (!AllFinite(horizontal_force_n, weight_per_length_n_per_m)) return Status::kNotFinite;
  T chord;
  if (Status s = MasslessLength(end, &chord); s != Status::kOk) return s;
  if (!(horizontal_force_n > T(0))) return Status::kHorizontalForceNotPositive;
  if (!(weight_per_length_n_per_m > T(0))) return Status::kWeightNotPositive;
  const T value = end.height_m / end.span_m * horizontal_force_n + T(0.5) * weight_per_length_n_per_m * chord;
  if (!ScalarMath<T>::IsFinite(value)) return Status::kOverflow;
  *vertical_force_b_n = value;
  return Status::kOk;
}

// (25): the smallest tbx for which nu <= nu_min, tau_min = w xb / nu_min.
template <typename T>
Status MinimumHorizontalForce(T span_m, T weight_per_length_n_per_m, T nu_min, T* tau_min_n) {
  if (tau_min_n == nullptr) return Status::kNullOutput;
  if (!AllFinite(span_m, weight_per_length_n_per_m, nu_min)) return Status::kNotFinite;
  if (!(span_m > T(0))) return Status::kSpanNotPositive;
  if (!(weight_per_length_n_per_m > T(0))) return Status::kWeightNotPositive;
  if (!(nu_min > T(0))) return Status::kTooSlack;
  const T value = weight_per_length_n_per_m * span_m / nu_min;
  if (!ScalarMath<T>::IsFinite(value)) return Status::kOverflow;
  *tau_min_n = value;
  return Status::kOk;
}

// papers/001 (9): the tension at the far end of a cable whose force at B is (tbx, tbz) and whose weight is
// w L0, i.e. sqrt(tbx^2 + (tbz - w L0)^2); the maximum along the cable is the larger of it and |tau_b|
// (tension grows monotonically with height along a catenary, so it peaks at an end).
template <typename T>
Status MaximumTension(T horizontal_force_n, T vertical_force_b_n, T unstrained_length_m, T weight_per_length_n_per_m,
                      T* max_tension_n) {
  using M = ScalarMath<T>;
  if (max_tension_n == nullptr) return Status::kNullOutput;
  if (!AllFinite(horizontal_force_n, vertical_force_b_n, unstrained_length_m, weight_per_length_n_per_m)) {
    return Status::kNotFinite;
  }
  if (!(horizontal_force_n > T(0))) return Status::kHorizontalForceNotPositive;
  if (!(unstrained_length_m > T(0))) return Status::kLengthNotPositive;
  if (!(weight_per_length_n_per_m > T(0))) return Status::kWeightNotPositive;
  const T vertical_a = vertical_force_b_n - weight_per_length_n_per_m * unstrained_length_m;
  const T larger = M::IsFinite(vertical_a) && (vertical_a * vertical_a > vertical_force_b_n * vertical_force_b_n)
                       ? vertical_a
                       : vertical_force_b_n;
  const T value = M::Sqrt(horizontal_force_n * horizontal_force_n + larger * larger);
  if (!M::IsFinite(value)) return Status::kOverflow;
  *max_tension_n = value;
  return Status::kOk;
}

}  // namespace cdpr::cable
