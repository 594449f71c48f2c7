// Test doubles of the drum drive and its encoder: they record the last command and let the test set the
// position and inject faults. No dynamics: a plant model (host_sim) does that.
#pragma once

#include <cstdint>

#include "hal/drum_actuator.h"

namespace cdpr::hal::testing {

class FakeDrumActuator final : public DrumActuator {
 public:
  FakeDrumActuator(float torque_limit_nm = 100.0f, float velocity_limit_rad_per_s = 50.0f) {
    status_.torque_limit_nm = torque_limit_nm;
    status_.velocity_limit_rad_per_s = velocity_limit_rad_per_s;
  }
  float last_torque_nm() const { return torque_nm_; }
  float last_velocity_rad_per_s() const { return velocity_rad_per_s_; }
  std::uint32_t command_count() const { return command_count_; }
  void SetDriveFault(bool fault) { status_.drive_fault = fault; }
  // A drive that refuses to engage / release its brake or to switch off: those commands return `status`
  // (and change nothing) until called again with kOk.
  void RefuseBrake(Status status) { brake_refusal_ = status; }
  void RefuseBrakeRelease(Status status) { release_refusal_ = status; }
  void RefuseDisable(Status status) { disable_refusal_ = status; }

 private:
  Status DoEnable(bool enabled) override {
    if (!enabled && disable_refusal_ != Status::kOk) return disable_refusal_;
    if (enabled && status_.drive_fault) return Status::kFailedPrecondition;
    status_.enabled = enabled;
    if (!enabled) torque_nm_ = velocity_rad_per_s_ = 0.0f;
    return Status::kOk;
  }
  Status DoSetBrake(bool engaged) override {
    if (engaged && brake_refusal_ != Status::kOk) return brake_refusal_;
    if (!engaged && release_refusal_ != Status::kOk) return release_refusal_;
    status_.brake_engaged = engaged;
    if (engaged) torque_nm_ = velocity_rad_per_s_ = 0.0f;
    return Status::kOk;
  }
  Status Ready() const {
    if (status_.drive_fault || !status_.enabled || status_.brake_engaged) return Status::kFailedPrecondition;
    return Status::kOk;
  }
  static float Clamp(float v, float limit, bool& clamped) {
    clamped = v > limit || v < -limit;
    return v > limit ? limit : (v < -limit ? -limit : v);
  }
  Status DoCommandTorque(float torque_nm) override {
    if (const Status ready = Ready(); ready != Status::kOk) return ready;
    bool clamped = false;
    torque_nm_ = Clamp(torque_nm, status_.torque_limit_nm, clamped);
    status_.mode = DrumCommandMode::kTorque;
    ++command_count_;
    return clamped ? Status::kOutOfRange : Status::kOk;
  }
  Status DoCommandVelocity(float velocity_rad_per_s) override {
    if (const Status ready = Ready(); ready != Status::kOk) return ready;
    bool clamped = false;
    velocity_rad_per_s_ = Clamp(velocity_rad_per_s, status_.velocity_limit_rad_per_s, clamped);
    status_.mode = DrumCommandMode::kVelocity;
    ++command_count_;
    return clamped ? Status::kOutOfRange : Status::kOk;
  }
  DrumActuatorStatus DoGetStatus() const override { return status_; }

  DrumActuatorStatus status_;
  float torque_nm_ = 0.0f;
  float velocity_rad_per_s_ = 0.0f;
  std::uint32_t command_count_ = 0;
  Status brake_refusal_ = Status::kOk;
  Status release_refusal_ = Status::kOk;
  Status disable_refusal_ = Status::kOk;
};

class FakeDrumEncoder final : public DrumEncoder {
 public:
  void Set(std::int64_t counts, std::int64_t timestamp_ns = 0) {
    reading_.counts = counts;
    reading_.timestamp_ns = timestamp_ns;
  }
  void SetResult(Status status) { result_ = status; }  // e.g. kDataLoss for a lost track

 private:
  Status DoRead(EncoderReading& reading) override {
    if (result_ != Status::kOk) return result_;
    reading = reading_;
    return Status::kOk;
  }
  EncoderReading reading_;
  Status result_ = Status::kOk;
};

}  // namespace cdpr::hal::testing
