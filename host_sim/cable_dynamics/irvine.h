// Test support: Irvine & Caughey's natural frequencies of a flat-sag cable (Irvine, Cable Structures, 1981,
// ch. 3), for an inclined cable taken along its chord: chord length L, chord tension T = H / cos(theta),
// the weight's component across the chord m g cos(theta). An independent reference: closed forms only.
#pragma once

#include <cmath>

namespace cdpr::cable_dynamics::testing {

struct IrvineFrequencies {
  double lambda_squared;
  double out_of_plane_hz;   // taut string: (1 / 2L) sqrt(T / m)
  double antisymmetric_hz;  // in-plane, no added tension: (1 / L) sqrt(T / m)
  double symmetric_hz;      // in-plane: tan(b/2) = b/2 - (4 / lambda^2) (b/2)^3, f = b / (2 pi L) sqrt(T / m)
};

// The first root x = b/2 of tan x = x - (4 / lambda^2) x^3. It lies in (pi/2, 3 pi/2), where
// tan x - x + (4 / lambda^2) x^3 rises from -inf to +inf (below pi/2 it is positive, since tan x > x):
// bisection to the last bit.
inline double SymmetricHalfRoot(double lambda_squared) {
  double lo = 0.5 * M_PI + 1e-12, hi = 1.5 * M_PI - 1e-12;
  for (int k = 0; k < 200; ++k) {
    const double x = 0.5 * (lo + hi);
    const double g = std::tan(x) - x + 4.0 / lambda_squared * x * x * x;
    (g > 0.0 ? hi : lo) = x;
  }
  return 0.5 * (lo + hi);
}

inline IrvineFrequencies Irvine(double span_m, double height_m, double horizontal_force_n, double mass_kg_per_m,
                                double gravity_m_per_s2, double axial_stiffness_n) {
  const double chord = std::hypot(span_m, height_m);
  const double cos_theta = span_m / chord;
  const double tension = horizontal_force_n / cos_theta;
  const double normal_weight = mass_kg_per_m * gravity_m_per_s2 * cos_theta;
  const double sag = normal_weight * chord * chord / (8.0 * tension);
  const double stretched_length = chord * (1.0 + 8.0 * std::pow(sag / chord, 2));
  IrvineFrequencies f{};
  f.lambda_squared =
      std::pow(normal_weight * chord / tension, 2) * chord / (tension * stretched_length / axial_stiffness_n);
  const double wave_speed = std::sqrt(tension / mass_kg_per_m);
  f.out_of_plane_hz = wave_speed / (2.0 * chord);
  f.antisymmetric_hz = wave_speed / chord;
  f.symmetric_hz = 2.0 * SymmetricHalfRoot(f.lambda_squared) * wave_speed / (2.0 * M_PI * chord);
  return f;
}

}  // namespace cdpr::cable_dynamics::testing
