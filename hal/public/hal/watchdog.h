// Independent watchdog: once started it resets the node unless fed within the timeout.
#pragma once

#include <cstdint>

#include "hal/status.h"

namespace cdpr::hal {

class Watchdog {
 public:
  // Starts with the given timeout; a started watchdog cannot be stopped (as on real hardware).
  // kInvalidArgument for 0, kOutOfRange when the hardware cannot time that long.
  Status Start(std::uint32_t timeout_ms) {
    if (timeout_ms == 0) return Status::kInvalidArgument;
    return DoStart(timeout_ms);
  }
  // kFailedPrecondition before Start.
  Status Feed() { return DoFeed(); }
  // True when the last reset was caused by this watchdog expiring.
  bool LastResetWasWatchdog() const { return DoLastResetWasWatchdog(); }

 protected:
  // Never deleted through the interface (no heap): non-virtual, so no vtable references operator delete.
  ~Watchdog() = default;

 private:
  virtual Status DoStart(std::uint32_t timeout_ms) = 0;
  virtual Status DoFeed() = 0;
  virtual bool DoLastResetWasWatchdog() const = 0;
};

}  // namespace cdpr::hal
