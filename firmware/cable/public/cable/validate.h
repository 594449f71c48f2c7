// Input checks shared by every entry point of the cable model: one place decides which bad input gets which
// status, so the order of the checks (non-finite first, then signs) is the same everywhere.
#pragma once

#include "cable/cable_types.h"
#include "cable/scalar_math.h"
#include "cable/status.h"

namespace cdpr::cable {

// Above this nu = w xb / tbx the sag terms grow like exp(nu / 2) and the cable is far outside any model's
// validity (papers/000 asks nu << 1); 50 keeps every intermediate of the float evaluation finite.
template <typename T>
constexpr T kMaxNu = T(50);

template <typename T>
constexpr bool AllFinite(T a) {
  return ScalarMath<T>::IsFinite(a);
}
template <typename T, typename... Rest>
constexpr bool AllFinite(T a, Rest... rest) {
  return ScalarMath<T>::IsFinite(a) && AllFinite(rest...);
}

// One test for many outputs: x * 0 is 0 for finite x and NaN for infinity or NaN, so the sum of the products
// is finite exactly when every operand is (a plain sum could overflow for large finite values).
template <typename T, typename... Rest>
constexpr bool AllFiniteFast(T a, Rest... rest) {
  return ScalarMath<T>::IsFinite(((a * T(0)) + ... + (rest * T(0))));
}

template <typename T>
Status ValidateCable(const CableProperties<T>& cable) {
  if (!AllFinite(cable.weight_per_length_n_per_m, cable.axial_stiffness_n)) return Status::kNotFinite;
  if (!(cable.weight_per_length_n_per_m > T(0))) return Status::kWeightNotPositive;
  if (!(cable.axial_stiffness_n > T(0))) return Status::kStiffnessNotPositive;
  return Status::kOk;
}

template <typename T>
Status ValidateEndpoint(const PlaneEndpoint<T>& end) {
  if (!AllFinite(end.span_m, end.height_m)) return Status::kNotFinite;
  if (!(end.span_m > T(0))) return Status::kSpanNotPositive;  // (16a)
  return Status::kOk;
}

namespace internal {

// Which check a bad input fails, in the one order every entry point uses: non-finite first, then signs.
template <typename T>
Status ClassifyShapeInputs(T horizontal_force_n, const PlaneEndpoint<T>& end, const CableProperties<T>& cable) {
  if (!AllFinite(horizontal_force_n, end.span_m, end.height_m, cable.weight_per_length_n_per_m,
                 cable.axial_stiffness_n)) {
    return Status::kNotFinite;
  }
  if (Status s = ValidateEndpoint(end); s != Status::kOk) return s;
  if (!(horizontal_force_n > T(0))) return Status::kHorizontalForceNotPositive;  // (16b)
  return ValidateCable(cable);
}

}  // namespace internal

// Checks (16a), (16b), w, EA and finiteness, and computes nu = w xb / tbx (21) when they pass.
// Good inputs take one combined test (this runs every control cycle); only bad ones are classified.
template <typename T>
Status ValidateShapeInputs(T horizontal_force_n, const PlaneEndpoint<T>& end, const CableProperties<T>& cable, T* nu) {
  const bool plausible = AllFiniteFast(horizontal_force_n, end.span_m, end.height_m, cable.weight_per_length_n_per_m,
                                       cable.axial_stiffness_n) &&
                         horizontal_force_n > T(0) && end.span_m > T(0) && cable.weight_per_length_n_per_m > T(0) &&
                         cable.axial_stiffness_n > T(0);
  if (!plausible) return internal::ClassifyShapeInputs(horizontal_force_n, end, cable);
  // Compared as w xb > kMaxNu tbx so that a tiny tbx cannot overflow the quotient first.
  if (cable.weight_per_length_n_per_m * end.span_m > kMaxNu<T> * horizontal_force_n) return Status::kTooSlack;
  *nu = cable.weight_per_length_n_per_m * end.span_m / horizontal_force_n;
  return Status::kOk;
}

}  // namespace cdpr::cable
