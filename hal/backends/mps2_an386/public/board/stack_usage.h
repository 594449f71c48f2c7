// The main stack's high-water mark. The reset handler paints the stack reserve (mps2_an386.ld, 16 KiB unless
// the image defines __stack_size) with a pattern; the deepest word no longer holding it bounds what the
// image has used so far. It is a measurement of the paths run, not a static bound.
#pragma once

#include <cstdint>

namespace cdpr::board {

std::uint32_t StackReserveBytes();
std::uint32_t StackHighWaterBytes();

}  // namespace cdpr::board
