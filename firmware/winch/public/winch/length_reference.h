// The unstrained-length reference the drum follows: the target L0 limited in speed and acceleration.
// A target that moves within the limits is followed without lag (its velocity is fed forward); a target
// that jumps (the first setpoint after a start) is approached at the limits and reached without overshoot
// (the speed never exceeds the one from which the remaining distance can still be braked, sqrt(2 a e)).
#pragma once

#include "cable/scalar_math.h"
#include "winch/clamp.h"

namespace cdpr::winch {

struct MotionLimits {
  float max_speed_m_per_s;
  float max_accel_m_per_s2;
};

class LengthReference {
 public:
  // Starts at `length_m` at rest: the resynchronisation after a start or a restart.
  void Reset(float length_m) {
    length_m_ = length_m;
    velocity_m_per_s_ = 0.0f;
  }

  // One control period dt_s towards `target_length_m`, which moves at `target_velocity_m_per_s`.
  // Returns true when a limit was active this step. Inline: it runs every control cycle.
  bool Step(float target_length_m, float target_velocity_m_per_s, const MotionLimits& limits, float dt_s);

  float length_m() const { return length_m_; }
  float velocity_m_per_s() const { return velocity_m_per_s_; }

 private:
  float length_m_ = 0.0f;
  float velocity_m_per_s_ = 0.0f;
};

namespace internal {
inline float Abs(float x) { return x < 0.0f ? -x : x; }
}  // namespace internal

inline bool LengthReference::Step(float target_length_m, float target_velocity_m_per_s, const MotionLimits& limits,
                                  float dt_s) {
  const float vmax = limits.max_speed_m_per_s;
  const float dv_max = limits.max_accel_m_per_s2 * dt_s;
  bool limited = false;
  const float feedforward = Clamp(target_velocity_m_per_s, -vmax, vmax);
  limited |= feedforward != target_velocity_m_per_s;
  // The error left after the feedforward has been applied for this step: 0 while tracking exactly.
  const float error = target_length_m - length_m_ - feedforward * dt_s;
  const float abs_error = internal::Abs(error);
  const float deadbeat = abs_error / dt_s;
  // The fastest speed from which steps slowing by a dt each still stop within the error e: the distance
  // they cover is v^2 / (2a) + v dt / 2 (the discrete form of sqrt(2 a e), which would overshoot).
  // The curve is planned at 90 % of the limit: on the curve's own edge, any rounding of the float length
  // would need more than the limit to stay on it and the reference would overshoot.
  const float braking_accel = 0.9f * limits.max_accel_m_per_s2;
  const float half_step = 0.5f * braking_accel * dt_s;
  const float braking =
      cable::ScalarMath<float>::Sqrt(half_step * half_step + 2.0f * braking_accel * abs_error) - half_step;
  const float correction = deadbeat < braking ? deadbeat : braking;
  float velocity = feedforward + (error < 0.0f ? -correction : correction);
  const float speed_limited = Clamp(velocity, -vmax, vmax);
  const float accel_limited = Clamp(speed_limited, velocity_m_per_s_ - dv_max, velocity_m_per_s_ + dv_max);
  limited |= accel_limited != velocity;
  velocity = accel_limited;
  velocity_m_per_s_ = velocity;
  length_m_ += velocity * dt_s;
  return limited;
}

}  // namespace cdpr::winch
