// Test double of the watchdog: the simulator's watchdog on a hal::Clock (hal/backends/sim); Expired() tells
// whether the code under test fed it in time.
#pragma once

#include "hal/sim/watchdog.h"

namespace cdpr::hal::testing {

using FakeWatchdog = sim::ClockWatchdog;

}  // namespace cdpr::hal::testing
