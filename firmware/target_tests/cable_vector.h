// One test vector of the on-target cable-model test: inputs exactly representable in float, the status the
// model must return, and the expected outputs from the literal formulas of papers/000 in __float128
// (tests/target/cable_vectors_gen.cc writes the table at build time).
#pragma once

#include <cstdint>

namespace cdpr::target_tests {

struct CableVectorCable {
  const char* name;
  float weight_per_length_n_per_m;
  float axial_stiffness_n;
};

struct CableVector {
  float horizontal_force_n;
  float span_m;
  float height_m;
  std::uint8_t cable;             // index into kVectorCables
  std::uint8_t expected_status;   // cdpr::cable::Status; kOk or kStrainTooLarge (eta >= 1) over the envelope
  double unstrained_length_m[3];  // L0 at order 1, 2, 3 (31)
  double tan_beta_b;              // (17)
  double tan_beta_a;
  double nu;   // (21)
  double eta;  // (36)
};

// The host's own float results on the same vectors (glibc libm), to set the target's beside them.
struct HostFloatErrors {
  double unstrained_length_m[3];  // max |L0_float - L0_ref| per order
  double tan_beta_b;
  double tan_beta_a;
  double length_ratio;  // max |error| / bound over L0 at every order
  double tan_ratio;     // max |error| / bound over both slopes
};

}  // namespace cdpr::target_tests
