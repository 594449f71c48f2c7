// Cold-start estimates for the Newton solves, from the inextensible catenary (papers/000 (10)-(17)), which
// is exact when EA = inf and close otherwise; the elastic straight cable bounds the taut case.
#pragma once

#include <limits>

#include "cable/scalar_math.h"
#include "catenary/profile.h"

namespace cdpr::catenary::internal {

// The inextensible catenary through A = (0,0), B = (X, Z) with horizontal force H: the slope at B, and L0.
// With mu = w / H, half_nu = mu X / 2, k = mu Z / (2 sinh(half_nu)) = sinh of the midspan slope angle m:
//   sb = sinh(m + half_nu),  L0 = 2 sqrt(1 + k^2) sinh(half_nu) / mu.
template <typename T>
void InextensibleShape(T span_m, T height_m, T horizontal_force_n, T w, T* slope_b, T* length_m) {
  using M = cable::ScalarMath<T>;
  const T half_nu = T(0.5) * w * span_m / horizontal_force_n;
  const T sh = M::Sinh(half_nu);
  const T ch = M::Sqrt(T(1) + sh * sh);
  const T k = T(0.5) * w * height_m / (horizontal_force_n * sh);
  const T qk = M::Sqrt(T(1) + k * k);
  *slope_b = k * ch + qk * sh;
  *length_m = T(2) * qk * sh * horizontal_force_n / w;
}

// h > 0 with sinh(h) / h = r, r > 1 (the inextensible sag parameter for a cable of length L0 between A and B,
// r = sqrt(L0^2 - Z^2) / X). Newton on log(sinh h / h) - log r, which is convex in h.
template <typename T>
T SolveSinhcInverse(T r_minus_one) {
  using M = cable::ScalarMath<T>;
  const T r = T(1) + r_minus_one;
  T h = r_minus_one < T(1) ? M::Sqrt(T(6) * r_minus_one) : M::Log(T(2) * r) + M::Log(M::Log(T(2) * r) + T(1));
  for (int i = 0; i < 40; ++i) {
    T f, df;
    if (h < T(1e-3)) {
      // log(sinh h / h) = h^2/6 - h^4/180 + ...; the residual against log1p(r - 1) stays accurate.
      const T h2 = h * h;
      f = h2 * (T(1) / T(6) - h2 / T(180)) - M::Log1p(r_minus_one);
      df = h * (T(1) / T(3) - h2 / T(45));
    } else {
      // log sinh h = h - log 2 + log1p(-exp(-2h)) never overflows.
      f = h - M::Log(T(2)) + M::Log1p(-M::Exp(T(-2) * h)) - M::Log(h) - M::Log1p(r_minus_one);
      const T coth = (T(1) + M::Exp(T(-2) * h)) / (T(1) - M::Exp(T(-2) * h));
      df = coth - T(1) / h;
    }
    T next = h - f / df;
    if (!(next > T(0))) next = T(0.5) * h;
    if (Abs(next - h) <= T(1e-12) * h) return next;
    h = next;
  }
  return h;
}

// Starting (H, Vb) for the forward solve.
template <typename T>
void ForwardInitialGuess(T span_m, T height_m, T l0, T w, T compliance_per_n, T* h_out, T* vb_out) {
  using M = cable::ScalarMath<T>;
  const T chord = M::Sqrt(span_m * span_m + height_m * height_m);
  T h;
  if (l0 > chord) {
    // r - 1 = (sqrt(L0^2 - Z^2) - X) / X = (L0 - c)(L0 + c) / (X (sqrt(L0^2 - Z^2) + X))
    const T root = M::Sqrt((l0 - height_m) * (l0 + height_m));
    const T r_minus_one = (l0 - chord) * (l0 + chord) / (span_m * (root + span_m));
    h = T(0.5) * w * span_m / SolveSinhcInverse(r_minus_one);
  } else {
    // Shorter than the chord: only the stretch makes it fit. The elastic straight cable's H, or the H at which
    // stretch and parabolic sag balance for L0 = chord, whichever is larger.
    const T straight = (chord / l0 - T(1)) / compliance_per_n * span_m / chord;
    const T balance =
        cable::ScalarMath<T>::Exp(M::Log(w * w * span_m * span_m * span_m / (T(24) * l0 * compliance_per_n)) / T(3));
    h = straight > balance ? straight : balance;
  }
  if (compliance_per_n > T(0)) {
    // H L0 / EA < X always (the sag adds span-wise length, never removes it).
    const T bound = T(0.9) * span_m / (l0 * compliance_per_n);
    if (h > bound) h = bound;
  }
  T sb, unused;
  InextensibleShape(span_m, height_m, h, w, &sb, &unused);
  if (!M::IsFinite(sb)) sb = T(0.5) * w * (l0 + height_m) / h;  // nearly vertical: the B side hangs (L0 + Z) / 2
  *h_out = h;
  *vb_out = h * sb;
}

}  // namespace cdpr::catenary::internal
