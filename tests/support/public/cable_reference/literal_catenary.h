// A literal transcription of (15), (17) and (31) of papers/000, exactly as printed. Not for control: in float
// it loses up to all its digits to cancellation in exp(mu xb) - 1 and in the differences of sinh (a median
// L0 error of millimetres, metres at worst, over CoGiRo's range). It is kept as the benchmark baseline, and in
// __float128 it is the independent test oracle of the reformulated model in catenary.h.
#pragma once

#include "cable/cable_types.h"
#include "cable/scalar_math.h"

namespace cdpr::cable::literal {

template <typename T>
struct LiteralEvaluation {
  T c1;
  T tan_beta_b;
  T tan_beta_a;
  T unstrained_length_m;
  T nu;
  T eta;
};

// No input checks: the caller guarantees (16a), (16b), w > 0, EA0 > 0.
template <typename T>
LiteralEvaluation<T> Evaluate(T tbx, T xb, T zb, T w, T ea, SeriesOrder order) {
  using M = ScalarMath<T>;
  const T mu = w / tbx;  // (14)
  const T e_plus = M::Exp(mu * xb);
  const T e_minus = M::Exp(-mu * xb);
  const T c1 = M::Log((M::Sqrt(mu * mu * zb * zb + e_plus + e_minus - T(2)) + mu * zb) / (e_plus - T(1)));  // (15)
  const T cb = mu * xb + c1;
  LiteralEvaluation<T> r{};
  r.c1 = c1;
  r.tan_beta_b = M::Sinh(cb);  // (17)
  r.tan_beta_a = M::Sinh(c1);
  // (31), term by term.
  T l0 = (M::Sinh(cb) - M::Sinh(c1)) / mu;
  if (order != SeriesOrder::kMassOnly) {
    l0 = l0 - tbx / (T(4) * ea * mu) * (T(2) * mu * xb - M::Sinh(T(2) * c1) + M::Sinh(T(2) * cb));
  }
  if (order == SeriesOrder::kThirdOrder) {
    l0 = l0 - tbx * tbx / (T(12) * ea * ea * mu) *
                  (T(9) * M::Sinh(c1) - T(9) * M::Sinh(cb) + M::Sinh(T(3) * c1) - M::Sinh(T(3) * cb));
  }
  r.unstrained_length_m = l0;
  r.nu = w * xb / tbx;  // (21)
  const T tan_max = (r.tan_beta_b * r.tan_beta_b > r.tan_beta_a * r.tan_beta_a) ? r.tan_beta_b : r.tan_beta_a;
  r.eta = tbx * M::Sqrt(T(1) + tan_max * tan_max) / ea;  // (36) with the largest tension along the cable
  return r;
}

}  // namespace cdpr::cable::literal
