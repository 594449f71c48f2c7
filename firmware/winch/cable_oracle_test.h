// What the winch's cable really is, from what its sensors read, computed without the cable library's code:
// the controller's tests compare its forward model and its feedback-tension correction with these.
//
// Cable end: Irvine's elastic catenary integrated from A along the unstrained arc s (H = tbx constant, the
// vertical force growing by w s; papers/000 (1a)/(1b) at s = L0), written out here in __float128:
//   b = tan(slope at A), H = |tau_A| / sqrt(1 + b^2), a = b + w L0 / H (tan of the slope at B)
//   xb = H L0 / EA0 + (H / w) (asinh a - asinh b)
//   zb = (H b L0 + w L0^2 / 2) / EA0 + (H / w) (sqrt(1 + a^2) - sqrt(1 + b^2))
//   |tau_B| = H sqrt(1 + a^2)
// Unstrained length at another tbx through that B: the literal (15), (31) of papers/000
// (cable_reference/literal_catenary.h) in __float128, not the reformulated float code the controller runs.
#pragma once

#include <cstdint>

#include "cable_reference/float128_math.h"
#include "cable_reference/literal_catenary.h"
#include "hal/drum_actuator.h"
#include "winch/config.h"
#include "winch_bench_test.h"

namespace cdpr::winch::testing {

using cable_reference::Quad;

struct ExactCable {
  Quad horizontal_force_n;  // tbx
  Quad span_m;              // xb
  Quad height_m;            // zb
  Quad tension_a_n;
  Quad tension_b_n;
};

inline ExactCable ExactCableEnd(Quad tension_a_n, Quad slope_a_rad, Quad unstrained_length_m, const WinchConfig& c) {
  using M = cable::ScalarMath<Quad>;
  const Quad w = c.weight_per_length_n_per_m;
  const Quad ea = c.axial_stiffness_n;
  const Quad b = sinq(slope_a_rad) / cosq(slope_a_rad);
  const Quad h = tension_a_n * cosq(slope_a_rad);
  const Quad l0 = unstrained_length_m;
  const Quad a = b + w * l0 / h;
  ExactCable e{};
  e.horizontal_force_n = h;
  e.span_m = h * l0 / ea + (h / w) * (M::Asinh(a) - M::Asinh(b));
  e.height_m = (h * b * l0 + w * l0 * l0 / 2) / ea + (h / w) * (M::Sqrt(1 + a * a) - M::Sqrt(1 + b * b));
  e.tension_a_n = tension_a_n;
  e.tension_b_n = h * M::Sqrt(1 + a * a);
  return e;
}

// L0 (31) at the configured series order for tbx through the cable end of `cable`.
inline Quad LiteralUnstrainedLength(Quad horizontal_force_n, const ExactCable& cable, const WinchConfig& c) {
  return cable::literal::Evaluate<Quad>(horizontal_force_n, cable.span_m, cable.height_m, c.weight_per_length_n_per_m,
                                        c.axial_stiffness_n, c.model_order)
      .unstrained_length_m;
}

// The unstrained length the encoder's counts stand for, from the configuration (hand-written, in __float128).
inline Quad EncoderLength(std::int64_t counts, const WinchConfig& c) {
  return Quad(c.length_at_zero_count_m) +
         Quad(counts) * 8 * atanq(Quad(1)) * Quad(c.drum_radius_m) / Quad(c.encoder_counts_per_turn);
}

// The cable the plant's sensors and encoder describe now (what the controller read in its last Step).
inline ExactCable MeasuredCable(Plant& plant, const WinchConfig& c) {
  hal::EncoderReading encoder{};
  hal::TensionReading tension{};
  hal::SlopeReading slope{};
  const bool read = plant.encoder.Read(encoder) == hal::Status::kOk &&
                    plant.tension.Read(tension) == hal::Status::kOk && plant.slope.Read(slope) == hal::Status::kOk;
  if (!read) return ExactCable{};  // zeros: every comparison with them fails
  return ExactCableEnd(Quad(tension.tension_n), Quad(slope.slope_rad), EncoderLength(encoder.counts, c), c);
}

}  // namespace cdpr::winch::testing
