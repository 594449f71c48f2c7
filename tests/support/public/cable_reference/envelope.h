// The accuracy envelope of the cable model (docs/cable_model_numerics.md) and a seeded sampler over it.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace cdpr::cable_reference {

struct SteelCable {
  const char* name;
  float weight_per_length_n_per_m;
  float axial_stiffness_n;
};

// CoGiRo: w from ../shared/data/cogiro.json "cable.weight_per_length_w", EA0 = E * A0 of the same file.
// Camera robot: w = 0.188 kg/m * 9.8 m/s^2 and EA0 = 1e8 N (a steel rope's order of magnitude; papers/001 treats the
// cable as inextensible).
inline constexpr SteelCable kCogiroCable{"cogiro", 0.62784f, 35e9f * 8.2051e-6f};
inline constexpr SteelCable kCameraRobotCable{"camera_robot", 0.188f * 9.8f, 1e8f};
// CoGiRo's cable at about half its EA0 (a thinner or more stretchy rope): the steep cables that reach the
// fixed-point model's strain limit within the envelope at half the force.
inline constexpr SteelCable kHalfStiffCable{"half_stiff", 0.62784f, 1.395e5f};

struct EnvelopePoint {
  float horizontal_force_n;
  float span_m;
  float height_m;
};

// xb in [0.1, 30] m, zb in [-15, 15] m, tbx in [10, 20000] N; span and force drawn log-uniformly so that the
// short spans and the slack cables, where the literal formulas fail worst, are as well covered as the rest.
class EnvelopeSampler {
 public:
  explicit EnvelopeSampler(std::uint64_t seed) : rng_(seed) {}
  EnvelopePoint Next() {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double span = 0.1 * std::pow(300.0, unit(rng_));
    const double height = -15.0 + 30.0 * unit(rng_);
    const double force = 10.0 * std::pow(2000.0, unit(rng_));
    return {float(force), float(span), float(height)};
  }

 private:
  std::mt19937_64 rng_;
};

// xb, zb, tbx at and inside the envelope's faces, with the near-horizontal and tiny-height cases where the
// literal formulas cancel worst: the fixed part of the on-target vectors.
inline std::vector<EnvelopePoint> EnvelopeCorners() {
  const float spans[] = {0.1f, 0.3f, 1.0f, 5.0f, 12.0f, 30.0f};
  const float heights[] = {-15.0f, -4.0f, -1e-3f, 0.0f, 1e-3f, 4.0f, 15.0f};
  const float forces[] = {10.0f, 50.0f, 300.0f, 2000.0f, 20000.0f};
  std::vector<EnvelopePoint> points;
  for (float xb : spans)
    for (float zb : heights)
      for (float tbx : forces) points.push_back({tbx, xb, zb});
  return points;
}

}  // namespace cdpr::cable_reference
