// One winch drum with its motor, seen at the drum axis (cogiro.json's inertia_at_drum_axis is the motor's
// inertia reflected through the belt, 0.03 kg m^2 * 3^2 = 0.27; the drum's own inertia is not given and is
// not added). Positive angle = cable paid out: L0 = length_at_zero_m + radius * angle.
//
//   J dw/dt = torque + radius * tension - damping * w
//
// The cable tension pulls the cable out (it helps paying out). Velocity mode is the drive's own velocity
// loop: a first-order response of bandwidth velocity_loop_hz with the torque it needs clamped to the drive's
// limit. The holding brake stops the drum (assumed stronger than any cable tension).
#pragma once

#include "hal/drum_actuator.h"

namespace cdpr::sim {

struct DrumSpec {
  double radius_m = 0.0675;
  double inertia_kg_m2 = 0.27;
  double damping_nm_s = 0.05;      // bearing and belt losses
  double torque_limit_nm = 400.0;  // assumed: holds 5000 N (tension_max) at r = 0.0675 m with margin
  double velocity_limit_rad_per_s = 100.0;
  double velocity_loop_hz = 100.0;
};

struct DrumState {
  double angle_rad = 0;
  double velocity_rad_per_s = 0;
  double torque_nm = 0;  // the motor torque applied during the last step
};

class DrumModel {
 public:
  DrumModel() = default;
  DrumModel(const DrumSpec& spec, double length_at_zero_m) : spec_(spec), length_at_zero_m_(length_at_zero_m) {}

  // Advances by dt_s with the drive's inputs and the cable's tension at the drum (held over the step).
  void Step(double dt_s, bool enabled, bool brake_engaged, hal::DrumCommandMode mode, double command, double tension_n);

  // The cable slips on the drum by `length_m` (paid out without the drum turning: the encoder misses it).
  void Slip(double length_m) { length_at_zero_m_ += length_m; }

  double unstrained_length_m() const { return length_at_zero_m_ + spec_.radius_m * state_.angle_rad; }
  const DrumState& state() const { return state_; }
  const DrumSpec& spec() const { return spec_; }

 private:
  DrumSpec spec_;
  double length_at_zero_m_ = 0;
  DrumState state_;
};

}  // namespace cdpr::sim
