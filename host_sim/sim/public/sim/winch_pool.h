// The winches of a run (up to kMaxWinches), either as WinchNode objects in this process or as winch
// processes (this binary started in winch mode), each stepped exactly once per tick. A process gets its
// WinchStart over a Unix socket pair (the start handshake), then each tick through its slot of the
// shared-memory tick board (tick_board.h: PlantToWinch in, WinchToPlant and its report back): only the
// clock and the plant's sensors and actuators travel there; every CAN frame goes over the bus.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "hal/sim/winch_io.h"
#include "sim/fault_bus.h"
#include "sim/winch_node.h"
#include "winch/config.h"

namespace cdpr::sim {

struct WinchStart {
  winch::WinchConfig config;
  BusFaultSpec faults;
  std::uint64_t seed = 0;
  char bus_uri[200] = {};
};

class WinchPool {
 public:
  virtual ~WinchPool() = default;
  // (Re)starts winch `node` (1..kMaxWinches) as a freshly booted controller. false with `error`.
  virtual bool Start(int node, const WinchStart& start, std::string* error) = 0;
  virtual void Kill(int node) = 0;
  virtual bool alive(int node) const = 0;
  virtual void StopAll() = 0;
  // One tick of every live winch. coordinator_frames[i]: the coordinator's frames sent since node i+1
  // started. Dead winches' drives hold (brake on, disabled), as a drive does when its controller is gone.
  virtual bool StepAll(int count, WinchIo* io, const std::uint64_t* coordinator_frames, WinchReport* reports,
                       std::string* error) = 0;
};

std::unique_ptr<WinchPool> MakeInProcessPool();
// `executable` is started as `executable --winch-process <fd> <board fd> <slot>` (RunWinchProcess).
std::unique_ptr<WinchPool> MakeProcessPool(const std::string& executable);

}  // namespace cdpr::sim
