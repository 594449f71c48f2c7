// Instructions per call under QEMU -icount shift=0 (one instruction = 1 ns of virtual time, SysTick at 25 MHz
// = 40 instructions per tick on mps2-an386 and mps2-an385): the shared core of the instruction benchmarks.
// A function is called `calls` times over a set of inputs through a non-inlined wrapper, and the same loop
// over an empty wrapper of the same shape is subtracted, so a figure includes the call and the input checks
// but not the loop. Resolution: 40 / calls instructions.
#pragma once

#include <cstdint>

#include "board/console.h"
#include "board/systick.h"

namespace cdpr::target_tests {

// A loop of known length: 2 instructions (subs, bne) per iteration. If SysTick does not advance once per 40
// instructions (QEMU run without -icount shift=0), every figure would be wrong: the caller fails instead.
inline bool CalibrateInstructionCounter() {
  constexpr std::uint32_t kIterations = 50000;
  std::uint32_t n = kIterations;
  const std::uint32_t start = board::systick::Now();
  asm volatile(
      "1: subs %0, %0, #1\n"
      "   bne 1b\n"
      : "+r"(n)
      :
      : "cc");
  const std::uint32_t ticks = board::systick::Elapsed(start, board::systick::Now());
  const std::uint32_t measured = ticks * board::systick::kInstructionsPerTickAtShift0;
  board::PutString("calibration: a loop of ");
  board::PutUnsigned(2 * kIterations);
  board::PutString(" instructions took ");
  board::PutUnsigned(ticks);
  board::PutString(" SysTick ticks = ");
  board::PutUnsigned(measured);
  board::PutString(" instructions\n");
  constexpr std::uint32_t expected = 2 * kIterations;
  return measured > expected - expected / 100 && measured < expected + expected / 100;
}

// Ticks for `calls` calls of f over the `count` inputs.
template <typename Input>
std::uint32_t Ticks(void (*f)(const Input&), const Input* inputs, std::uint32_t count, std::uint32_t calls) {
  const std::uint32_t start = board::systick::Now();
  for (std::uint32_t i = 0; i < calls; ++i) f(inputs[i % count]);
  return board::systick::Elapsed(start, board::systick::Now());
}

// Instructions per call of f in hundredths, the loop over `empty` subtracted.
template <typename Input>
std::uint32_t CentiInstructionsPerCall(void (*f)(const Input&), void (*empty)(const Input&), const Input* inputs,
                                       std::uint32_t count, std::uint32_t calls) {
  const std::uint32_t base = Ticks(empty, inputs, count, calls);
  const std::uint32_t ticks = Ticks(f, inputs, count, calls);
  const std::uint64_t net = ticks > base ? ticks - base : 0;
  return static_cast<std::uint32_t>((net * board::systick::kInstructionsPerTickAtShift0 * 100 + calls / 2) / calls);
}

inline void PutCenti(std::uint32_t centi) { board::PutRatio(centi, 100, 2); }
inline std::uint32_t RoundedCenti(std::uint32_t centi) { return (centi + 50) / 100; }

}  // namespace cdpr::target_tests
