// Test doubles of the exit-point sensors: the test sets the value (any float, NaN included) and the status.
#pragma once

#include <cstdint>

#include "hal/cable_sensors.h"

namespace cdpr::hal::testing {

class FakeTensionSensor final : public TensionSensor {
 public:
  void Set(float tension_n, std::int64_t timestamp_ns = 0) {
    reading_.tension_n = tension_n;
    reading_.timestamp_ns = timestamp_ns;
    has_sample_ = true;
  }
  void SetResult(Status status) { result_ = status; }

 private:
  Status DoRead(TensionReading& reading) override {
    if (result_ != Status::kOk) return result_;
    if (!has_sample_) return Status::kUnavailable;
    reading = reading_;
    return Status::kOk;
  }
  TensionReading reading_;
  Status result_ = Status::kOk;
  bool has_sample_ = false;
};

class FakeSlopeSensor final : public SlopeSensor {
 public:
  void Set(float slope_rad, std::int64_t timestamp_ns = 0) {
    reading_.slope_rad = slope_rad;
    reading_.timestamp_ns = timestamp_ns;
    has_sample_ = true;
  }
  void SetResult(Status status) { result_ = status; }

 private:
  Status DoRead(SlopeReading& reading) override {
    if (result_ != Status::kOk) return result_;
    if (!has_sample_) return Status::kUnavailable;
    reading = reading_;
    return Status::kOk;
  }
  SlopeReading reading_;
  Status result_ = Status::kOk;
  bool has_sample_ = false;
};

}  // namespace cdpr::hal::testing
