// One test vector of the on-target fixed-point cable-model test: quantized inputs, the status the model must
// return, the exact outputs of the literal formulas in __float128 at those inputs rounded to the outputs' Q
// formats with the issue-14 bound in output units, and the host's own fixed-point outputs, which an integer
// model must reproduce bit for bit (tests/target/cable_fixed_vectors_gen.cc writes the table at build time).
#pragma once

#include <cstdint>

namespace cdpr::target_tests {

struct FixedVectorCable {
  const char* name;
  std::int32_t weight_per_length_q24;
  std::int32_t axial_stiffness_n;
};

struct FixedVector {
  std::int32_t horizontal_force_q16;
  std::int32_t span_q20;
  std::int32_t height_q20;
  std::uint8_t cable;            // index into kFixedVectorCables
  std::uint8_t expected_status;  // cdpr::cable::Status: kOk, kTooSlack or kStrainTooLarge over the envelope
  std::int32_t length_q20[3];    // exact L0 (31) at order 1, 2, 3, rounded
  std::int32_t length_bound[3];  // (10 um + 1e-6 L0) in Q20 units, less the half unit of the rounding above
  std::int32_t tan_beta_b_q22;   // exact (17), rounded
  std::int32_t tan_beta_a_q22;
  std::int32_t tan_b_bound;  // 1e-5 (1 + |tan|) in Q22 units, less half a unit
  std::int32_t tan_a_bound;
  // The host's outputs: {L0 order 1, 2, 3}, {tan_b, tan_a, nu} and {eta, -, -} at order 3.
  std::int32_t host[3][3];
};

}  // namespace cdpr::target_tests
