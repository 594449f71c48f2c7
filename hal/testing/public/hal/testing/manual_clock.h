// Fake time for unit tests: the simulator's clock and control tick (hal/backends/sim), set by the test.
#pragma once

#include "hal/sim/manual_clock.h"

namespace cdpr::hal::testing {

using ManualClock = sim::ManualClock;
using ManualControlTick = sim::ManualControlTick;

}  // namespace cdpr::hal::testing
