// The smoothstep 3 u^2 - 2 u^3 of u clamped to [0, 1]: 0 and 1 with zero slope at both ends, the blend the
// coordinator ramps things in with (a calibrated model's share, a resumed trajectory's speed and offset).
#pragma once

namespace cdpr::coordinator {

inline double SmoothStep(double u) {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  return u * u * (3.0 - 2.0 * u);
}

}  // namespace cdpr::coordinator
