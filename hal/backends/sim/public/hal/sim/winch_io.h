// What crosses between the plant and one winch controller per tick: the sensor samples and the drive's
// status going to the winch, the drive commands coming back. A plain struct, so the same HAL objects
// (winch_hal.h) serve a winch in the plant's process and one in its own process (through the shared-memory
// tick board, host_sim/sim/tick_board.h).
#pragma once

#include <cstdint>

#include "hal/cable_sensors.h"
#include "hal/drum_actuator.h"
#include "hal/status.h"

namespace cdpr::hal::sim {

struct PlantToWinch {
  std::int64_t time_ns = 0;
  EncoderReading encoder{};
  Status encoder_status = hal::Status::kUnavailable;
  TensionReading tension{};
  Status tension_status = hal::Status::kUnavailable;
  SlopeReading slope{};
  Status slope_status = hal::Status::kUnavailable;
  bool drive_fault = false;
  float torque_limit_nm = 0;
  float velocity_limit_rad_per_s = 0;
};

struct WinchToPlant {
  bool enabled = false;
  bool brake_engaged = true;
  DrumCommandMode mode = hal::DrumCommandMode::kVelocity;
  float command = 0;  // N m or rad/s at the drum axis, by `mode`
};

struct WinchIo {
  PlantToWinch in;
  WinchToPlant out;
};

}  // namespace cdpr::hal::sim

// The simulator's plant and winch hosts exchange these (host_sim/sim).
namespace cdpr::sim {

using hal::sim::PlantToWinch;
using hal::sim::WinchIo;
using hal::sim::WinchToPlant;

}  // namespace cdpr::sim
