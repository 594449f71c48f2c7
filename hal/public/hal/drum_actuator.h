// The winch drum's motor drive (torque or velocity command, enable, holding brake) and its encoder.
// Units at the drum axis (after the gear/belt): N m, rad/s. Positive = paying cable out.
#pragma once

#include <cstdint>

#include "hal/finite.h"
#include "hal/status.h"

namespace cdpr::hal {

enum class DrumCommandMode : std::uint8_t {
  kTorque = 0,
  kVelocity,
};

struct DrumActuatorStatus {
  bool enabled = false;
  bool brake_engaged = true;  // a drive that has not been told otherwise holds the brake
  bool drive_fault = false;   // the drive reports a fault (over-current, over-temperature, ...)
  DrumCommandMode mode = DrumCommandMode::kVelocity;
  float torque_limit_nm = 0.0f;  // what the drive can deliver (> 0), for the controller's saturation
  float velocity_limit_rad_per_s = 0.0f;
};

class DrumActuator {
 public:
  // Power stage on/off. Disabling drops any command; the brake is independent (see SetBrake).
  Status Enable(bool enabled) { return DoEnable(enabled); }

  // Engages (true) or releases (false) the holding brake. With the brake engaged, commands are refused.
  Status SetBrake(bool engaged) { return DoSetBrake(engaged); }

  // kInvalidArgument for a non-finite command, kOutOfRange above the drive's limit (the command is then
  // clamped to the limit, not ignored), kFailedPrecondition when disabled or braked.
  Status CommandTorque(float torque_nm) {
    if (!IsFinite(torque_nm)) return Status::kInvalidArgument;
    return DoCommandTorque(torque_nm);
  }
  Status CommandVelocity(float velocity_rad_per_s) {
    if (!IsFinite(velocity_rad_per_s)) return Status::kInvalidArgument;
    return DoCommandVelocity(velocity_rad_per_s);
  }

  DrumActuatorStatus GetStatus() const { return DoGetStatus(); }

 protected:
  // Never deleted through the interface (no heap): non-virtual, so no vtable references operator delete.
  ~DrumActuator() = default;

 private:
  virtual Status DoEnable(bool enabled) = 0;
  virtual Status DoSetBrake(bool engaged) = 0;
  virtual Status DoCommandTorque(float torque_nm) = 0;
  virtual Status DoCommandVelocity(float velocity_rad_per_s) = 0;
  virtual DrumActuatorStatus DoGetStatus() const = 0;
};

struct EncoderReading {
  std::int64_t counts = 0;        // multi-turn position; the scaling (counts per drum turn) is configuration
  std::int64_t timestamp_ns = 0;  // when the position was latched, on the HAL clock
};

class DrumEncoder {
 public:
  // kDataLoss when the encoder reports a fault (lost track, communication error).
  Status Read(EncoderReading& reading) { return DoRead(reading); }

 protected:
  // Never deleted through the interface (no heap): non-virtual, so no vtable references operator delete.
  ~DrumEncoder() = default;

 private:
  virtual Status DoRead(EncoderReading& reading) = 0;
};

}  // namespace cdpr::hal
