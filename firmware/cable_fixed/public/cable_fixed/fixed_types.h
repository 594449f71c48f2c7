// Inputs and outputs of the fixed-point cable model: every quantity an int32 in a binary Q format
// (value = raw / 2^F), F in the name. Ranges and rounding: docs/cable_model_numerics.md, section 8.
#pragma once

#include <cstdint>

namespace cdpr::cable_fixed {

// Q formats of the interface.
inline constexpr int kForceBits = 16;   // N:   tbx in (0, 32768)
inline constexpr int kLengthBits = 20;  // m:   xb, zb, L0 in (-2048, 2048), 0.95 um steps
inline constexpr int kWeightBits = 24;  // N/m: w in (0, 128)
inline constexpr int kSlopeBits = 22;   // tan(beta) in (-512, 512)
inline constexpr int kNuBits = 28;      // nu in [0, 8]
inline constexpr int kEtaBits = 31;     // eta in [0, 1)

struct CableProperties {
  std::int32_t weight_per_length_q24;  // w = linear density * g, N/m
  std::int32_t axial_stiffness_n;      // EA0, N (integer newtons)
};

struct PlaneEndpoint {
  std::int32_t span_q20;    // xb > 0, m
  std::int32_t height_q20;  // zb, m, B above A when positive
};

struct CableEvaluation {
  std::int32_t unstrained_length_q20;  // L0 (31) at the requested order, m
  std::int32_t tan_beta_b_q22;         // (17)
  std::int32_t tan_beta_a_q22;
  std::int32_t nu_q28;   // w xb / tbx (21)
  std::int32_t eta_q31;  // max tension / EA0 (36)
};

struct LengthChange {
  std::int32_t change_q20;  // L0(to) - L0(from) at fixed B, m
};

}  // namespace cdpr::cable_fixed
