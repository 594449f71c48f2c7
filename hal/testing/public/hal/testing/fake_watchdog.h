// Test double of the watchdog: the simulator's watchdog on a hal::Clock (hal/backends/sim); Expired() tells
// whether the code under test fed it in time. A class of its own (not an alias), so a test can name its
// destructor.
#pragma once

#include "hal/sim/watchdog.h"

namespace cdpr::hal::testing {

class FakeWatchdog final : public sim::ClockWatchdog {
 public:
  using ClockWatchdog::ClockWatchdog;
};

}  // namespace cdpr::hal::testing
