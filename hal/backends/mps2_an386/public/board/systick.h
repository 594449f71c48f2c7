// SysTick as a free-running 24-bit down-counter for instruction counting. On mps2-an386 it is clocked at
// 25 MHz; under QEMU with -icount shift=0 one instruction is 1 ns of virtual time, so one tick is 40
// instructions. Its interrupt stays disabled.
#pragma once

#include <cstdint>

namespace cdpr::board::systick {

inline constexpr std::uint32_t kClockHz = 25'000'000;
inline constexpr std::uint32_t kInstructionsPerTickAtShift0 = 40;  // 1e9 insn/s virtual / 25e6 ticks/s
inline constexpr std::uint32_t kMask = 0x00FF'FFFF;

// Starts the counter from its maximum, with the processor clock (CLKSOURCE = 1) and no interrupt.
void Start();
// The current counter value (counts down).
std::uint32_t Now();
// Ticks from `earlier` to `later`, two Now() values less than 2^24 ticks apart.
constexpr std::uint32_t Elapsed(std::uint32_t earlier, std::uint32_t later) { return (earlier - later) & kMask; }

}  // namespace cdpr::board::systick
