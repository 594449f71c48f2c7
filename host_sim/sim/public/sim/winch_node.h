// One winch as the simulation runs it: the unchanged firmware controller (firmware/winch) on the simulated
// HAL (hal/backends/sim: winch_hal.h over a WinchIo), its own lockstep clock, and its bus endpoint wrapped for lockstep
// delivery and fault injection. The same class runs inside the plant's process and in a winch process (winch_process).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "hal/host/bus.h"
#include "hal/sim/manual_clock.h"
#include "hal/sim/parameter_storage.h"
#include "hal/sim/watchdog.h"
#include "hal/sim/winch_hal.h"
#include "hal/sim/winch_io.h"
#include "sim/fault_bus.h"
#include "sim/lockstep_can.h"
#include "winch/config.h"
#include "winch/winch_controller.h"

namespace cdpr::sim {

// What the winch reports back each tick beside its drive commands (for the log and the summary).
struct WinchReport {
  std::uint8_t state = 0;  // protocol::WinchState
  std::uint8_t fault = 0;  // winch::FaultCode
  float target_length_m = 0;
  float reference_length_m = 0;
  float drum_velocity_command_rad_per_s = 0;
  float nu = 0;
  float eta = 0;
  std::uint32_t deadline_misses = 0;
  std::uint64_t wire_frames = 0;  // frames this node has put on the bus since it started
  std::uint64_t wire_bits = 0;
};

class WinchNode {
 public:
  // Opens `bus_uri` (receive timestamps from the node's lockstep clock). false with `error` naming the bus.
  bool Open(const std::string& bus_uri, const winch::WinchConfig& config, const BusFaultSpec& faults,
            std::uint64_t seed, std::string* error);

  // One control tick: waits until the coordinator's frames up to `coordinator_frames_total` are in, then runs
  // the controller once at in.time_ns. false when the frames did not arrive within the timeout.
  bool Step(const PlantToWinch& in, std::uint64_t coordinator_frames_total, WinchToPlant* out, WinchReport* report);
  // One control tick against the wall clock (host_sim/realtime's robot emulator): the controller runs at
  // in.time_ns on whatever frames have arrived by then, waiting for none.
  void StepNow(const PlantToWinch& in, WinchToPlant* out, WinchReport* report);

  const winch::WinchController& controller() const { return *controller_; }

 private:
  void RunController(WinchToPlant* out, WinchReport* report);

  hal::sim::ManualClock clock_;
  std::unique_ptr<hal::host::HostCan> endpoint_;
  std::unique_ptr<LockstepCan> lockstep_;
  std::unique_ptr<FaultyCan> faulty_;
  WinchIo io_;
  hal::sim::SimDrumActuator drum_{io_};
  hal::sim::SimDrumEncoder encoder_{io_};
  hal::sim::SimTensionSensor tension_{io_};
  hal::sim::SimSlopeSensor slope_{io_};
  hal::sim::RamParameterStorage<64> storage_;
  std::unique_ptr<hal::sim::ClockWatchdog> watchdog_;
  std::unique_ptr<winch::WinchController> controller_;
};

}  // namespace cdpr::sim
