// The HAL of one winch, backed by the simulation: sensors read the newest plant sample in a WinchIo, the
// drive writes its commands into it. The firmware cannot tell these from real drivers.
#pragma once

#include <cstdint>

#include "hal/cable_sensors.h"
#include "hal/drum_actuator.h"
#include "hal/sim/winch_io.h"

namespace cdpr::hal::sim {

class SimDrumActuator final : public DrumActuator {
 public:
  explicit SimDrumActuator(WinchIo& io) : io_(io) {}

 private:
  Status DoEnable(bool enabled) override {
    io_.out.enabled = enabled;
    if (!enabled) io_.out.command = 0;
    return Status::kOk;
  }
  Status DoSetBrake(bool engaged) override {
    io_.out.brake_engaged = engaged;
    if (engaged) io_.out.command = 0;
    return Status::kOk;
  }
  Status Command(DrumCommandMode mode, float value, float limit) {
    if (!io_.out.enabled || io_.out.brake_engaged) return Status::kFailedPrecondition;
    io_.out.mode = mode;
    Status s = Status::kOk;
    if (value > limit) value = limit, s = Status::kOutOfRange;
    if (value < -limit) value = -limit, s = Status::kOutOfRange;
    io_.out.command = value;
    return s;
  }
  Status DoCommandTorque(float torque_nm) override {
    return Command(DrumCommandMode::kTorque, torque_nm, io_.in.torque_limit_nm);
  }
  Status DoCommandVelocity(float velocity_rad_per_s) override {
    return Command(DrumCommandMode::kVelocity, velocity_rad_per_s, io_.in.velocity_limit_rad_per_s);
  }
  DrumActuatorStatus DoGetStatus() const override {
    DrumActuatorStatus s;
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

class SimDrumEncoder final : public DrumEncoder {
 public:
  explicit SimDrumEncoder(const WinchIo& io) : io_(io) {}

 private:
  Status DoRead(EncoderReading& r) override {
    if (io_.in.encoder_status == Status::kOk) r = io_.in.encoder;
    return io_.in.encoder_status;
  }
  const WinchIo& io_;
};

// Passes each timestamped sample on once: kUnavailable for a sample already returned (HAL: "no new sample"),
// so a stuck gauge goes stale. Shared by the tension and slope sensors.
class FreshSampleGate {
 public:
  template <typename Reading>
  Status Take(Status status, const Reading& sample, Reading& out) {
    if (status != Status::kOk) return status;
    if (returned_ && sample.timestamp_ns == last_timestamp_ns_) return Status::kUnavailable;
    out = sample;
    last_timestamp_ns_ = sample.timestamp_ns;
    returned_ = true;
    return Status::kOk;
  }

 private:
  std::int64_t last_timestamp_ns_ = 0;
  bool returned_ = false;
};

class SimTensionSensor final : public TensionSensor {
 public:
  explicit SimTensionSensor(const WinchIo& io) : io_(io) {}

 private:
  Status DoRead(TensionReading& r) override { return gate_.Take(io_.in.tension_status, io_.in.tension, r); }
  const WinchIo& io_;
  FreshSampleGate gate_;
};

class SimSlopeSensor final : public SlopeSensor {
 public:
  explicit SimSlopeSensor(const WinchIo& io) : io_(io) {}

 private:
  Status DoRead(SlopeReading& r) override { return gate_.Take(io_.in.slope_status, io_.in.slope, r); }
  const WinchIo& io_;
  FreshSampleGate gate_;
};

}  // namespace cdpr::hal::sim
