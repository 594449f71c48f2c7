// Float envelope points and cables rounded to the fixed-point model's Q formats, and the exact values of
// those quantized inputs in __float128, so a reference evaluates the very inputs the fixed-point model saw.
#pragma once

#include <cmath>
#include <cstdint>

#include "cable/status.h"
#include "cable_fixed/fixed_types.h"
#include "cable_reference/envelope.h"
#include "cable_reference/float128_math.h"

namespace cdpr::cable_reference {

inline std::int32_t ToQ(double value, int fraction_bits) {
  return static_cast<std::int32_t>(std::llround(std::ldexp(value, fraction_bits)));
}
inline Quad FromQ(std::int32_t raw, int fraction_bits) { return Quad(raw) / Quad(std::ldexp(1.0, fraction_bits)); }

struct FixedPoint {
  std::int32_t horizontal_force_q16;
  cable_fixed::PlaneEndpoint end;
};

inline FixedPoint ToFixed(const EnvelopePoint& p) {
  return {ToQ(p.horizontal_force_n, cable_fixed::kForceBits),
          {ToQ(p.span_m, cable_fixed::kLengthBits), ToQ(p.height_m, cable_fixed::kLengthBits)}};
}

inline cable_fixed::CableProperties ToFixed(const SteelCable& c) {
  return {ToQ(c.weight_per_length_n_per_m, cable_fixed::kWeightBits),
          static_cast<std::int32_t>(std::llround(double(c.axial_stiffness_n)))};
}

}  // namespace cdpr::cable_reference

namespace cdpr::cable_reference {

// The fixed-point model's validity limits as its header states them (nu < 4, eta <= 1/8), applied to the
// exact nu and eta of a reference evaluation: the status the model must return there. `near_edge` is set
// when the exact value is so close to a limit (within the model's own nu and eta error, 1e-7 here with
// room) that the side it lands on is a matter of rounding; a test leaves those points out.
inline cable::Status ExpectedFixedStatus(Quad nu, Quad eta, bool* near_edge) {
  constexpr double kMaxNu = 4.0, kMaxEta = 0.125, kMargin = 1e-6;
  *near_edge = std::fabs(double(nu) - kMaxNu) < kMargin || std::fabs(double(eta) - kMaxEta) < kMargin;
  if (double(nu) >= kMaxNu) return cable::Status::kTooSlack;
  if (double(eta) > kMaxEta) return cable::Status::kStrainTooLarge;
  return cable::Status::kOk;
}

}  // namespace cdpr::cable_reference
