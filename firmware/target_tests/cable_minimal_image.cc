// The smallest image that uses the cable model the way a winch does each cycle (Evaluate<float> at order 3
// and C1), without the test table or the console: its size is the footprint of the model plus the board.
// Passes when a CoGiRo-like cable evaluates with kOk and an L0 just under the chord (stretched by ~0.3 %).
#include "cable/catenary.h"

volatile float cable_input[3] = {800.0f, 6.9f, -4.8f};  // tbx, xb, zb: volatile so nothing is folded

int main() {
  using namespace cdpr::cable;
  const CableProperties<float> cable{0.62784f, 35e9f * 8.2051e-6f};
  const PlaneEndpoint<float> end{cable_input[1], cable_input[2]};
  CableEvaluation<float> e{};
  float c1 = 0.0f;
  if (Evaluate(cable_input[0], end, cable, SeriesOrder::kThirdOrder, &e) != Status::kOk) return 1;
  if (IntegrationConstantC1(cable_input[0], end, cable.weight_per_length_n_per_m, &c1) != Status::kOk) return 2;
  float chord = 0.0f;
  if (MasslessLength(end, &chord) != Status::kOk) return 3;
  // Sag lengthens the cable by w^2 xb^3 / (24 tbx^2) ~ 9 um here; the strain shortens it by ~ 23 mm.
  return (e.unstrained_length_m < chord && e.unstrained_length_m > chord * 0.99f) ? 0 : 4;
}
