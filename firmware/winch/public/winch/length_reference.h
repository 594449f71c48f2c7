// The unstrained-length reference the drum follows: the target L0 limited in speed and acceleration.
// A target that moves within the limits is followed without lag (its velocity is fed forward); a target
// that jumps (the first setpoint after a start) is approached at the limits and reached without overshoot
// (the speed never exceeds the one from which the remaining distance can still be braked, sqrt(2 a e)).
#pragma once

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
  // Returns true when a limit was active this step.
  bool Step(float target_length_m, float target_velocity_m_per_s, const MotionLimits& limits, float dt_s);

  float length_m() const { return length_m_; }
  float velocity_m_per_s() const { return velocity_m_per_s_; }

 private:
  float length_m_ = 0.0f;
  float velocity_m_per_s_ = 0.0f;
};

}  // namespace cdpr::winch
