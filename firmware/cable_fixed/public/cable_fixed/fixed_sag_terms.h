// The hyperbolic terms of sag_terms.h (firmware/cable) in integers, for h = nu / 2 in [0, 4): sigma =
// sinh(h)/h, S = sinh(h), C = cosh(h). Taylor series below h = 1/2; above, the series at h/8 and three
// doublings sigma(2x) = sigma(x) C(x), S(2x) = 2 S C, C(2x) = 1 + 2 S^2, which multiply relative errors
// instead of amplifying absolute ones. Q formats and truncation errors: docs/cable_model_numerics.md, 8.2.
#pragma once

#include <cstdint>

#include "fixed_point/q_math.h"

namespace cdpr::cable_fixed {

struct FixedSagTerms {
  std::int32_t sinhc_half_nu_q28;  // sigma in [1, 6.9)
  std::int32_t sinh_half_nu_q26;   // S in [0, 27.3)
  std::int32_t cosh_half_nu_q26;   // C in [1, 27.4)
};

namespace internal {

// Horner in x^2 (Q30) over Q30 coefficients, highest first: c0 + x2 (c1 + x2 (c2 + ...)).
template <int N>
[[gnu::always_inline]] inline std::int32_t EvenSeriesQ30(std::int32_t x2_q30, const std::int32_t (&coefficients)[N]) {
  std::int32_t sum = coefficients[N - 1];
  for (int i = N - 2; i >= 0; --i) {
    sum = coefficients[i] + static_cast<std::int32_t>(fixed_point::MulShift(x2_q30, sum, 30));
  }
  return sum;
}

// 1/(2n+1)! and 1/(2n)! in Q30. Below x = 1/16 the first omitted terms are x^6/7! < 1.2e-11 and
// x^6/6! < 8.3e-11; below x = 1/2, x^10/11! < 2.4e-11 and x^10/10! < 2.7e-10.
inline constexpr std::int32_t kSinhcShort[3] = {1 << 30, 178956971, 8947849};
inline constexpr std::int32_t kCoshShort[3] = {1 << 30, 1 << 29, 44739243};
inline constexpr std::int32_t kSinhcLong[5] = {1 << 30, 178956971, 8947849, 213044, 2959};
inline constexpr std::int32_t kCoshLong[5] = {1 << 30, 1 << 29, 44739243, 1491308, 26630};

}  // namespace internal

// h in Q29, 0 < h < 4 (checked by the caller through nu < 8).
[[gnu::always_inline]] inline FixedSagTerms ComputeFixedSagTerms(std::int32_t half_nu_q29) {
  using fixed_point::MulShift;
  const bool doubled = half_nu_q29 >= (1 << 28);                         // h >= 1/2
  const std::int32_t x = doubled ? half_nu_q29 >> 2 : half_nu_q29 << 1;  // h / 8 or h in Q30
  const auto x2 = static_cast<std::int32_t>(MulShift(x, x, 30));
  std::int32_t sigma, cosh;
  if (half_nu_q29 < (1 << 25)) {  // h < 1/16: every CoGiRo cable in its workspace
    sigma = internal::EvenSeriesQ30(x2, internal::kSinhcShort);
    cosh = internal::EvenSeriesQ30(x2, internal::kCoshShort);
  } else {
    sigma = internal::EvenSeriesQ30(x2, internal::kSinhcLong);
    cosh = internal::EvenSeriesQ30(x2, internal::kCoshLong);
  }
  const auto sinh = static_cast<std::int32_t>(MulShift(x, sigma, 30));
  FixedSagTerms t{sigma >> 2, sinh >> 4, cosh >> 4};  // truncated to the formats the model works in
  if (doubled) {
    for (int i = 0; i < 3; ++i) {
      const std::int32_t s = t.sinh_half_nu_q26;
      const std::int32_t c = t.cosh_half_nu_q26;
      t.sinhc_half_nu_q28 = static_cast<std::int32_t>(MulShift(t.sinhc_half_nu_q28, c, 26));
      t.sinh_half_nu_q26 = static_cast<std::int32_t>(MulShift(s, c, 25));
      t.cosh_half_nu_q26 = (1 << 26) + static_cast<std::int32_t>(MulShift(s, s, 25));
    }
  }
  return t;
}

}  // namespace cdpr::cable_fixed
