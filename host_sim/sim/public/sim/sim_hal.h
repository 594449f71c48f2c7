// The HAL of one winch, backed by the simulation: sensors read the newest plant sample in a WinchIo, the
// drive writes its commands into it. The firmware cannot tell these from real drivers.
#pragma once

#include <cstdint>

#include "hal/cable_sensors.h"
#include "hal/drum_actuator.h"
#include "sim/winch_io.h"

namespace cdpr::sim {

class SimDrumActuator final : public hal::DrumActuator {
 public:
  explicit SimDrumActuator(WinchIo& io) : io_(io) {}

 private:
  hal::Status DoEnable(bool enabled) override {
    io_.out.enabled = enabled;
    if (!enabled) io_.out.command = 0;
    return hal::Status::kOk;
  }
  hal::Status DoSetBrake(bool engaged) override {
    io_.out.brake_engaged = engaged;
    if (engaged) io_.out.command = 0;
    return hal::Status::kOk;
  }
  hal::Status Command(hal::DrumCommandMode mode, float value, float limit) {
    if (!io_.out.enabled || io_.out.brake_engaged) return hal::Status::kFailedPrecondition;
    io_.out.mode = mode;
    hal::Status s = hal::Status::kOk;
    if (value > limit) value = limit, s = hal::Status::kOutOfRange;
    if (value < -limit) value = -limit, s = hal::Status::kOutOfRange;
    io_.out.command = value;
    return s;
  }
  hal::Status DoCommandTorque(float torque_nm) override {
    return Command(hal::DrumCommandMode::kTorque, torque_nm, io_.in.torque_limit_nm);
  }
  hal::Status DoCommandVelocity(float velocity_rad_per_s) override {
    return Command(hal::DrumCommandMode::kVelocity, velocity_rad_per_s, io_.in.velocity_limit_rad_per_s);
  }
  hal::DrumActuatorStatus DoGetStatus() const override {
    hal::DrumActuatorStatus s;
    s.enabled = io_.out.enabled;
    s.brake_engaged = io_.out.brake_engaged;
    s.drive_fault = io_.in.drive_fault;
    s.mode = io_.out.mode;
    s.torque_limit_nm = io_.in.torque_limit_nm;
    s.velocity_limit_rad_per_s = io_.in.velocity_limit_rad_per_s;
    return s;
  }
  WinchIo& io_;
};

class SimDrumEncoder final : public hal::DrumEncoder {
 public:
  explicit SimDrumEncoder(const WinchIo& io) : io_(io) {}

 private:
  hal::Status DoRead(hal::EncoderReading& r) override {
    if (io_.in.encoder_status == hal::Status::kOk) r = io_.in.encoder;
    return io_.in.encoder_status;
  }
  const WinchIo& io_;
};

// Passes each timestamped sample on once: kUnavailable for a sample already returned (HAL: "no new sample"),
// so a stuck gauge goes stale. Shared by the tension and slope sensors.
class FreshSampleGate {
 public:
  template <typename Reading>
  hal::Status Take(hal::Status status, const Reading& sample, Reading& out) {
    if (status != hal::Status::kOk) return status;
    if (returned_ && sample.timestamp_ns == last_timestamp_ns_) return hal::Status::kUnavailable;
    out = sample;
    last_timestamp_ns_ = sample.timestamp_ns;
    returned_ = true;
    return hal::Status::kOk;
  }

 private:
  std::int64_t last_timestamp_ns_ = 0;
  bool returned_ = false;
};

class SimTensionSensor final : public hal::TensionSensor {
 public:
  explicit SimTensionSensor(const WinchIo& io) : io_(io) {}

 private:
  hal::Status DoRead(hal::TensionReading& r) override { return gate_.Take(io_.in.tension_status, io_.in.tension, r); }
  const WinchIo& io_;
  FreshSampleGate gate_;
};

class SimSlopeSensor final : public hal::SlopeSensor {
 public:
  explicit SimSlopeSensor(const WinchIo& io) : io_(io) {}

 private:
  hal::Status DoRead(hal::SlopeReading& r) override { return gate_.Take(io_.in.slope_status, io_.in.slope, r); }
  const WinchIo& io_;
  FreshSampleGate gate_;
};

}  // namespace cdpr::sim
