// The per-cycle cable model of firmware/cable (catenary.h, papers/000 (17), (21), (31), (36)) in integers,
// for cores without an FPU (Cortex-M0+/M3): int32 values in Q formats, int64 intermediates, no float, no
// libm, no 64-bit division, no heap. The same Status codes, checked in the same order, as the float
// Evaluate; an input or result outside the representable range is refused with a status, never wrapped.
//
// Precision promised over xb in [0.1, 30] m, zb in [-15, 15] m, tbx in [10, 20000] N for steel cables like
// CoGiRo's and the camera robot's (and ones half and a quarter as stiff), wherever the model returns kOk:
// |L0 - L0_ref| <= 10 um + 1e-6 L0, |tan(beta) error| <= 1e-5 (1 + |tan(beta)|), against the exact formulas
// (cable_fixed_accuracy_test) both at the same quantized inputs and at the caller's unquantized ones. The
// second needs the model's validity limits: eta <= 1/8 and nu < 4 (kStrainTooLarge, kTooSlack, the float
// model's statuses for the same kind of cable). Beyond them the quantization of xb and tbx (half a unit of
// Q20 and Q16) is amplified past the bound: dL0/dxb grows like eta L0 / xb on a steep, stretched cable, and
// like exp(nu / 2) on a slack one (measured 1.1-7x the bound at eta 0.25-1, 1.2x at nu 5; no steel cable
// comes near either: eta 1/8 is a strain of 12.5 %, several times the breaking strain of wire rope).
// The Q format, range and rounding of every step, and the error budget: docs/cable_model_numerics.md, section 8.
#pragma once

#include <cstdint>

#include "cable/cable_types.h"
#include "cable/status.h"
#include "cable_fixed/fixed_sag_terms.h"
#include "cable_fixed/fixed_types.h"
#include "fixed_point/q_math.h"

namespace cdpr::cable_fixed {

using cable::SeriesOrder;
using cable::Status;

namespace internal {

constexpr bool IsValidOrder(SeriesOrder order) {
  return order == SeriesOrder::kMassOnly || order == SeriesOrder::kMassAndElastic || order == SeriesOrder::kThirdOrder;
}

// |k| below 256 in Q23, with room for k^2 + 1 below 2^62 in Q46 (fixed_point::Sqrt's range).
inline constexpr std::int64_t kMaxMidspanSlopeQ23 = INT32_MAX - 65536;
inline constexpr std::int32_t kOneQ31 = INT32_MAX;  // 1 - 2^-31: eta, strain and their products stay below
// The validity limits of the header comment: eta <= 1/8 in Q31, nu < 4 (w xb < tbx 2^30 in Q44 / Q16).
inline constexpr std::int32_t kMaxEtaQ31 = std::int32_t{1} << 28;
inline constexpr int kMaxNuShift = 30;

}  // namespace internal

// (16a), (16b), w, EA in the float model's order, then nu = w xb / tbx (21) in Q28; nu >= 4 is kTooSlack
// (the float model's limit is 50; the fixed-point hyperbolic terms would reach h = nu / 2 < 4, but the
// precision promise holds only below nu = 4, see the header comment).
inline Status ValidateFixedShapeInputs(std::int32_t horizontal_force_q16, const PlaneEndpoint& end,
                                       const CableProperties& cable, std::int32_t* nu_q28) {
  if (end.span_q20 <= 0) return Status::kSpanNotPositive;
  if (horizontal_force_q16 <= 0) return Status::kHorizontalForceNotPositive;
  if (cable.weight_per_length_q24 <= 0) return Status::kWeightNotPositive;
  if (cable.axial_stiffness_n <= 0) return Status::kStiffnessNotPositive;
  // nu = (w xb in Q44) / (tbx in Q16) in Q28; nu >= 4 exactly when w xb >= tbx 2^30 (integers, no rounding).
  // Below it the quotient (within one unit) is at most 2^30; the narrowing is range-tested all the same.
  const std::uint64_t w_xb_q44 =
      std::uint64_t(std::uint32_t(cable.weight_per_length_q24)) * std::uint32_t(end.span_q20);
  const std::uint64_t tbx = std::uint32_t(horizontal_force_q16);
  if (w_xb_q44 >= tbx << internal::kMaxNuShift) return Status::kTooSlack;
  const std::uint32_t nu = fixed_point::Quotient(w_xb_q44, tbx, 0);
  if (nu > std::uint32_t{1} << internal::kMaxNuShift) return Status::kTooSlack;
  *nu_q28 = static_cast<std::int32_t>(nu);
  return Status::kOk;
}

// The per-cycle evaluation: L0 at `order`, tan(beta) at both ends, nu and eta. Writes `out` only on kOk.
// After the input checks: kOverflow when |k| = |sinh(m)| >= 256 or |tan(beta)| >= 512, kStrainTooLarge when
// eta > 1/8 (the computed eta, in Q31; a strain or strain product reaching 1 implies it and is refused
// before it overflows), then kOverflow when L0 is not in (0, 2048) m.
inline Status Evaluate(std::int32_t horizontal_force_q16, const PlaneEndpoint& end, const CableProperties& cable,
                       SeriesOrder order, CableEvaluation* out) {
  using fixed_point::FitsInt32;
  using fixed_point::MulShift;
  using fixed_point::RoundShift;
  if (out == nullptr) return Status::kNullOutput;
  if (!internal::IsValidOrder(order)) return Status::kInvalidOrder;
  std::int32_t nu = 0;
  if (Status s = ValidateFixedShapeInputs(horizontal_force_q16, end, cable, &nu); s != Status::kOk) return s;
  const FixedSagTerms t = ComputeFixedSagTerms(nu);  // h = nu / 2: the same raw value in Q29
  const std::int32_t sigma = t.sinhc_half_nu_q28;
  const std::int32_t sinh = t.sinh_half_nu_q26;
  const std::int32_t cosh = t.cosh_half_nu_q26;

  // k = sinh(m) = zb / (xb sigma) (13) in Q23, q = cosh(m) = sqrt(1 + k^2) in Q23.
  const std::uint32_t abs_zb = end.height_q20 < 0 ? 0u - std::uint32_t(end.height_q20) : std::uint32_t(end.height_q20);
  const std::uint32_t abs_k =
      fixed_point::Quotient(abs_zb, std::uint64_t(std::uint32_t(end.span_q20)) * std::uint32_t(sigma), 51);
  if (abs_k > std::uint32_t{internal::kMaxMidspanSlopeQ23}) return Status::kOverflow;
  const auto k = static_cast<std::int32_t>(end.height_q20 < 0 ? -std::int64_t(abs_k) : std::int64_t(abs_k));
  const auto q =
      static_cast<std::int32_t>(fixed_point::Sqrt(std::uint64_t(std::int64_t{k} * k) + (std::uint64_t{1} << 46)));

  // (17) with sinh(m +- h) expanded: tan_b = k C + q S, tan_a = k C - q S, summed in Q49 and rounded once.
  // No cancellation issue in fixed point: the absolute error does not grow when the two terms nearly cancel.
  const std::int64_t kc = std::int64_t{k} * cosh;
  const std::int64_t qs = std::int64_t{q} * sinh;
  const std::int64_t tan_b = RoundShift(kc + qs, 27);
  const std::int64_t tan_a = RoundShift(kc - qs, 27);
  if (!FitsInt32(tan_b) || !FitsInt32(tan_a)) return Status::kOverflow;

  // strain s = tbx / EA0 and eta = s (q C + |k| S) (36) in Q31; each product below is <= eta.
  if (std::int64_t{horizontal_force_q16} >= (std::int64_t{cable.axial_stiffness_n} << 16)) {
    return Status::kStrainTooLarge;
  }
  const std::uint32_t strain_u =
      fixed_point::Quotient(std::uint32_t(horizontal_force_q16), std::uint32_t(cable.axial_stiffness_n), 15);
  if (strain_u > std::uint32_t{internal::kOneQ31}) return Status::kStrainTooLarge;
  const auto s = static_cast<std::int32_t>(strain_u);
  const std::int64_t sq64 = MulShift(s, q, 23);
  if (sq64 > internal::kOneQ31) return Status::kStrainTooLarge;
  const auto sq = static_cast<std::int32_t>(sq64);
  const std::int64_t sqc64 = MulShift(sq, cosh, 26);
  if (sqc64 > internal::kOneQ31) return Status::kStrainTooLarge;
  const auto sqc = static_cast<std::int32_t>(sqc64);
  const auto s_abs_k = static_cast<std::int32_t>(MulShift(s, k < 0 ? -k : k, 23));
  const std::int64_t eta = sqc64 + MulShift(s_abs_k, sinh, 26);
  if (eta > internal::kMaxEtaQ31) return Status::kStrainTooLarge;

  // (31) in the sag terms (section 3 of the doc) with 1 + 2k^2 = 2q^2 - 1 and 1 + 4k^2 = 4q^2 - 3, so every
  // factor is a length of the cable or a product below eta:
  //   first  = xb q sigma
  //   second = s (xb/2) (1 + (1 + 2k^2) C sigma) = (s q C) first - (xb/2) (s C sigma - s)
  //   third  = s^2 first (q^2 + S^2 (1 + 4k^2) / 3) = first ((s q)^2 + (4/3) (s q S)^2 - (s S)^2)
  const std::int64_t xq = MulShift(end.span_q20, q, 23);
  if (xq > INT32_MAX) return Status::kOverflow;
  const std::int64_t first64 = MulShift(static_cast<std::int32_t>(xq), sigma, 28);
  if (first64 > INT32_MAX) return Status::kOverflow;
  const auto first = static_cast<std::int32_t>(first64);
  std::int64_t length = first;
  if (order != SeriesOrder::kMassOnly) {
    const auto sc = static_cast<std::int32_t>(MulShift(s, cosh, 26));          // Q31
    const auto sc_sigma = static_cast<std::int32_t>(MulShift(sc, sigma, 31));  // Q28, < 8
    const std::int32_t excess = sc_sigma - (s >> 3);                           // Q28, >= 0
    length -= MulShift(sqc, first, 31) - MulShift(end.span_q20, excess, 29);
  }
  if (order == SeriesOrder::kThirdOrder) {
    const auto sqs = static_cast<std::int32_t>(MulShift(sq, sinh, 26));  // Q31
    const auto ss = static_cast<std::int32_t>(MulShift(s, sinh, 26));    // Q31
    const std::int64_t sqs2 = MulShift(sqs, sqs, 33);                    // Q29
    constexpr std::int32_t kFourThirdsQ30 = 1431655765;
    const std::int64_t bracket = MulShift(sq, sq, 33) + MulShift(static_cast<std::int32_t>(sqs2), kFourThirdsQ30, 30) -
                                 MulShift(ss, ss, 33);  // Q29, < 7/3
    length += MulShift(first, static_cast<std::int32_t>(bracket), 29);
  }
  if (length <= 0 || length > INT32_MAX) return Status::kOverflow;
  *out = CableEvaluation{static_cast<std::int32_t>(length), static_cast<std::int32_t>(tan_b),
                         static_cast<std::int32_t>(tan_a), nu, static_cast<std::int32_t>(eta)};
  return Status::kOk;
}

// L0(to_tbx) - L0(from_tbx) at `order` through the same B: the winch's feedback-tension correction. In fixed
// point the difference of two Q20 lengths carries no cancellation beyond their own absolute errors, so it
// is the difference of two evaluations; its error is at most the sum of theirs. The status is the first
// evaluation's that is not kOk (from, then to). Writes `out` only on kOk.
inline Status UnstrainedLengthChange(std::int32_t from_tbx_q16, std::int32_t to_tbx_q16, const PlaneEndpoint& end,
                                     const CableProperties& cable, SeriesOrder order, LengthChange* out) {
  if (out == nullptr) return Status::kNullOutput;
  CableEvaluation from{}, to{};
  if (Status s = Evaluate(from_tbx_q16, end, cable, order, &from); s != Status::kOk) return s;
  if (Status s = Evaluate(to_tbx_q16, end, cable, order, &to); s != Status::kOk) return s;
  *out = LengthChange{to.unstrained_length_q20 - from.unstrained_length_q20};
  return Status::kOk;
}

}  // namespace cdpr::cable_fixed
