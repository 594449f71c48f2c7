// The smallest image that uses the fixed-point cable model the way a winch without an FPU does each cycle
// (Evaluate at order 3), without the test table: its size is the footprint of the model plus the board, and
// scripts/check_no_float.sh proves that no floating-point helper is linked into it.
// Passes when a CoGiRo-like cable evaluates with kOk and an L0 just under the chord (stretched by ~0.3 %).
#include <cstdint>

#include "cable_fixed/fixed_catenary.h"

// tbx = 800 N (Q16), xb = 6.9 m, zb = -4.8 m (Q20): volatile so nothing is folded.
volatile std::int32_t cable_input[3] = {800 << 16, 7235174, -5033165};

int main() {
  using namespace cdpr::cable_fixed;
  const CableProperties cable{10533407, 287179};  // w = 0.62784 N/m in Q24, EA0 in N
  const PlaneEndpoint end{cable_input[1], cable_input[2]};
  CableEvaluation e{};
  if (Evaluate(cable_input[0], end, cable, SeriesOrder::kThirdOrder, &e) != Status::kOk) return 1;
  // chord = sqrt(6.9^2 + 4.8^2) = 8.4053 m = 8813654 units; the strain shortens the cable by ~ 23 mm.
  constexpr std::int32_t kChordQ20 = 8813654;
  return (e.unstrained_length_q20 < kChordQ20 && e.unstrained_length_q20 > kChordQ20 - kChordQ20 / 100) ? 0 : 4;
}
