// The hyperbolic terms of the inextensible catenary through A = (0,0) and B = (xb, zb), in a form that keeps
// float accuracy when the sag is small (docs/cable_model_numerics.md derives it).
//
// With mu = w / tbx (14) and the half sag parameter h = mu xb / 2 = nu / 2, the catenary parameter
// u(x) = mu x + C1 runs from C1 at A to Cb = C1 + 2h at B; its mid-span value m = C1 + h satisfies
//   zb = (2/mu) sinh(m) sinh(h)     (13, after cosh(a) - cosh(b) = 2 sinh((a+b)/2) sinh((a-b)/2))
// so sinh(m) = (zb / xb) / sigma with sigma = sinh(h) / h. sinh(m) is the cable's slope at mid-span.
// Everything the model needs follows from h, sigma, S = sinh(h), C = cosh(h), k = sinh(m), q = cosh(m),
// with no exp(mu xb) - 1 and no difference of nearly equal sinh: the literal (15) and (31) lose up to
// all their digits in float to exactly those cancellations.
#pragma once

#include <limits>

#include "cable/scalar_math.h"

namespace cdpr::cable {

template <typename T>
struct SagTerms {
  T half_nu;        // h = w xb / (2 tbx)
  T sinhc_half_nu;  // sigma = sinh(h) / h, 1 at h = 0
  T sinh_half_nu;   // S = sinh(h)
  T cosh_half_nu;   // C = cosh(h)
  T midspan_slope;  // k = sinh(m) = (zb / xb) / sigma
  T cosh_midspan;   // q = cosh(m) = sqrt(1 + k^2)
};

namespace internal {

// Taylor series of sinh(h)/h = sum h^(2n) / (2n+1)!, by Horner from the highest kept term (coefficient of
// h^(2n) over that of h^(2n-2) is 1 / ((2n)(2n+1))). `Terms` is chosen so that the first omitted term is
// below the type's epsilon on the interval where the series is used (see ComputeSagTerms).
template <typename T, int Terms>
constexpr T SinhcSeries(T h) {
  const T h2 = h * h;
  T sum = T(1);
  for (int n = Terms - 1; n >= 1; --n) {
    sum = T(1) + sum * h2 / T((2 * n) * (2 * n + 1));
  }
  return sum;
}

// A type numeric_limits does not describe (__float128 under -std=c++17) takes the longer series.
template <typename T>
constexpr bool kSinglePrecision = std::numeric_limits<T>::is_specialized&& std::numeric_limits<T>::digits <= 24;

}  // namespace internal

// h > 0 and finite, h <= kMaxNu / 2, checked by the caller. Inlined: it runs once per cable per control cycle
// and a call costs the M4 more than the series itself.
template <typename T>
[[gnu::always_inline]] inline SagTerms<T> ComputeSagTerms(T half_nu, T height_over_span) {
  using M = ScalarMath<T>;
  SagTerms<T> t{};
  t.half_nu = half_nu;
  if (half_nu < T(1)) {
    if constexpr (internal::kSinglePrecision<T>) {
      // Float: 4 terms below h = 1/8 (first omitted term h^8 / 9! <= 1.6e-13), 6 terms up to h = 1 (h^12 / 13! <=
      // 1.6e-10); both far below float's 6e-8.
      // Every CoGiRo cable in its workspace is on the short path (nu < 0.05).
      t.sinhc_half_nu =
          half_nu < T(0.125) ? internal::SinhcSeries<T, 4>(half_nu) : internal::SinhcSeries<T, 6>(half_nu);
    } else {
      // Double and long double: 11 terms up to h = 1 (first omitted term 1/23! = 3.9e-23).
      t.sinhc_half_nu = internal::SinhcSeries<T, 11>(half_nu);
    }
    t.sinh_half_nu = half_nu * t.sinhc_half_nu;
    t.cosh_half_nu = M::Sqrt(T(1) + t.sinh_half_nu * t.sinh_half_nu);
  } else {
    // No cancellation here: exp(-h) <= 0.37 exp(h).
    const T e = M::Exp(half_nu);
    const T inv_e = T(1) / e;
    t.sinh_half_nu = T(0.5) * (e - inv_e);
    t.cosh_half_nu = T(0.5) * (e + inv_e);
    t.sinhc_half_nu = t.sinh_half_nu / half_nu;
  }
  // An overflowing zb / xb (a vertical cable) propagates to the outputs, which the caller checks.
  t.midspan_slope = height_over_span / t.sinhc_half_nu;
  t.cosh_midspan = M::Sqrt(T(1) + t.midspan_slope * t.midspan_slope);
  return t;
}

}  // namespace cdpr::cable
