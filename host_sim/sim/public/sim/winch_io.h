// What crosses between the plant and one winch controller per tick: the sensor samples and the drive's
// status going to the winch, the drive commands coming back. A plain struct, so the same HAL objects
// (sim_hal.h) serve a winch in the plant's process and one in its own process (copied over a pipe).
#pragma once

#include <cstdint>

#include "hal/cable_sensors.h"
#include "hal/drum_actuator.h"
#include "hal/status.h"

namespace cdpr::sim {

struct PlantToWinch {
  std::int64_t time_ns = 0;
  hal::EncoderReading encoder{};
  hal::Status encoder_status = hal::Status::kUnavailable;
  hal::TensionReading tension{};
  hal::Status tension_status = hal::Status::kUnavailable;
  hal::SlopeReading slope{};
  hal::Status slope_status = hal::Status::kUnavailable;
  bool drive_fault = false;
  float torque_limit_nm = 0;
  float velocity_limit_rad_per_s = 0;
};

struct WinchToPlant {
  bool enabled = false;
  bool brake_engaged = true;
  hal::DrumCommandMode mode = hal::DrumCommandMode::kVelocity;
  float command = 0;  // N m or rad/s at the drum axis, by `mode`
};

struct WinchIo {
  PlantToWinch in;
  WinchToPlant out;
};

}  // namespace cdpr::sim
