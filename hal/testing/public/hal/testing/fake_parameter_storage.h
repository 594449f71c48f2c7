// Test double of parameter storage: the simulator's RAM storage (hal/backends/sim), with which a test checks
// that values survive only after Commit() and injects a failing medium.
#pragma once

#include <cstddef>

#include "hal/sim/parameter_storage.h"

namespace cdpr::hal::testing {

template <std::size_t kCapacity = 64>
using FakeParameterStorage = sim::RamParameterStorage<kCapacity>;

}  // namespace cdpr::hal::testing
