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
  T half_nu;         // h = w xb / (2 tbx)
  T sinhc_half_nu;   // sigma = sinh(h) / h, 1 at h = 0
  T sinh_half_nu;    // S = sinh(h)
  T cosh_half_nu;    // C = cosh(h)
  T midspan_slope;   // k = sinh(m) = (zb / xb) / sigma
  T cosh_midspan;    // q = cosh(m) = sqrt(1 + k^2)
};

namespace internal {

// Number of Taylor terms of sinh(h)/h = sum h^(2n) / (2n+1)! used below h = 1: the first omitted term,
// 1/(2N+1)!, is below the type's epsilon (N = 6: 1.6e-10 for float; N = 11: 3.9e-23 for double and the x87
// long double).
template <typename T>
constexpr int kSinhcTerms = std::numeric_limits<T>::digits <= 24 ? 6 : 11;

template <typename T>
constexpr T SinhcSeries(T h) {
  const T h2 = h * h;
  // Horner from the highest term: coefficient of h^(2n) relative to h^(2n-2) is 1 / ((2n)(2n+1)).
  T sum = T(1);
  for (int n = kSinhcTerms<T> - 1; n >= 1; --n) {
    sum = T(1) + sum * h2 / T((2 * n) * (2 * n + 1));
  }
  return sum;
}

}  // namespace internal

// h > 0 and finite, h <= kMaxNu / 2, checked by the caller.
template <typename T>
SagTerms<T> ComputeSagTerms(T half_nu, T height_over_span) {
  using M = ScalarMath<T>;
  SagTerms<T> t{};
  t.half_nu = half_nu;
  if (half_nu < T(1)) {
    t.sinhc_half_nu = internal::SinhcSeries(half_nu);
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
  t.midspan_slope = height_over_span / t.sinhc_half_nu;
  t.cosh_midspan = M::Sqrt(T(1) + t.midspan_slope * t.midspan_slope);
  return t;
}

}  // namespace cdpr::cable
