// The explicit forward model: where the cable end B really is, from what the winch measures at its exit point
// A (tension magnitude and slope of the cable leaving A) and the unstrained length it has paid out.
// It is the elastic catenary (1a)/(1b) of papers/000 evaluated at s = 0 (where x = z = 0), solved for (xb, zb):
// no iteration. Rewritten without the cancellations of the literal logarithm and tension difference
// (docs/cable_model_numerics.md, section 5):
//   with b = tan(slope at A), lambda = w L0 / tbx, a = b + lambda = tbz / tbx,
//   xb = L0 [tbx / EA0 + asinh(d) / lambda]   where d = a sqrt(1 + b^2) - b sqrt(1 + a^2) = sinh(asinh a - asinh b)
//   zb = L0 [tbx (a + b) / (2 EA0) + (a + b) / (sqrt(1 + a^2) + sqrt(1 + b^2))]
#pragma once

#include "cable/cable_types.h"
#include "cable/scalar_math.h"
#include "cable/status.h"
#include "cable/validate.h"

namespace cdpr::cable {

template <typename T>
struct CableEndEstimate {
  PlaneEndpoint<T> end;  // B in the cable plane, A at the origin
  T horizontal_force_n;  // tbx
  T vertical_force_b_n;  // tbz, the cable's pull on the platform is (-tbx, -tbz) in the plane
  T tension_b_n;         // |tau_b|
};

namespace internal {

// asinh(d) / d, accurate for small d; d >= 0.
template <typename T>
T AsinhOverArgument(T d) {
  using M = ScalarMath<T>;
  if (d < T(1e-2)) {
    // 1 - d^2/6 + 3 d^4/40 - 5 d^6/112: the next term, 35 d^8 / 1152, is below 3e-18 at d = 1e-2.
    const T d2 = d * d;
    return T(1) + d2 * (T(-1) / T(6) + d2 * (T(3) / T(40) + d2 * (T(-5) / T(112))));
  }
  const T q = M::Sqrt(T(1) + d * d);
  return M::Log1p(d + d * d / (T(1) + q)) / d;
}

}  // namespace internal

// tension_a_n: |tau| at A (the force the tension sensor sees); tan_slope_a: dz/dx of the cable leaving A
// towards B (negative when it goes down); unstrained_length_m: L0 between A and B.
template <typename T>
Status EstimateCableEnd(T tension_a_n, T tan_slope_a, T unstrained_length_m, const CableProperties<T>& cable,
                        CableEndEstimate<T>* out) {
  using M = ScalarMath<T>;
  if (out == nullptr) return Status::kNullOutput;
  if (!AllFiniteFast(tension_a_n, unstrained_length_m, cable.weight_per_length_n_per_m, cable.axial_stiffness_n)) {
    return Status::kNotFinite;
  }
  if (__builtin_isnan(tan_slope_a)) return Status::kNotFinite;
  if (!M::IsFinite(tan_slope_a)) return Status::kSlopeNotBelowVertical;
  if (!(tension_a_n > T(0))) return Status::kTensionNotPositive;
  if (!(unstrained_length_m > T(0))) return Status::kLengthNotPositive;
  // ValidateCable's statuses without its finiteness check, done above.
  if (!(cable.weight_per_length_n_per_m > T(0))) return Status::kWeightNotPositive;
  if (!(cable.axial_stiffness_n > T(0))) return Status::kStiffnessNotPositive;

  const T b = tan_slope_a;
  const T qb = M::Sqrt(T(1) + b * b);
  const T tbx = tension_a_n / qb;
  if (!(tbx > T(0))) return Status::kHorizontalForceNotPositive;  // slope so steep that tbx underflows
  const T weight = cable.weight_per_length_n_per_m * unstrained_length_m;
  if (weight > kMaxNu<T> * tbx) return Status::kTooSlack;
  const T lambda = weight / tbx;
  const T a = b + lambda;
  const T qa = M::Sqrt(T(1) + a * a);

  // d / lambda, where d = sinh(asinh a - asinh b). When a and b have the same sign, d = (a^2 - b^2) /
  // (a qb + b qa) = lambda (a + b) / (a qb + b qa) has no cancellation. Otherwise |a|, |b| <= lambda and
  // d = lambda + a (qb - 1) - b (qa - 1) with q - 1 = x^2 / (1 + q).
  T d_over_lambda;
  if (a * b > T(0)) {
    d_over_lambda = (a + b) / (a * qb + b * qa);
  } else {
    d_over_lambda = T(1) + (a * (b * b / (T(1) + qb)) - b * (a * a / (T(1) + qa))) / lambda;
  }
  const T d = d_over_lambda * lambda;
  const T strain = tbx / cable.axial_stiffness_n;
  const T span = unstrained_length_m * (strain + internal::AsinhOverArgument(d) * d_over_lambda);
  const T height = unstrained_length_m * ((a + b) * (T(0.5) * strain + T(1) / (qa + qb)));
  CableEndEstimate<T> e{};
  e.end = PlaneEndpoint<T>{span, height};
  e.horizontal_force_n = tbx;
  e.vertical_force_b_n = a * tbx;
  e.tension_b_n = qa * tbx;
  if (!AllFiniteFast(span, height, e.vertical_force_b_n, e.tension_b_n)) return Status::kOverflow;
  *out = e;
  return Status::kOk;
}

}  // namespace cdpr::cable
