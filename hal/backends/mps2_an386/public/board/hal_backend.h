// The hal:: interfaces the mps2-an386 board provides to an image: SysTick as the control tick and the clock,
// an IWDG-like watchdog counted on it, and a loopback CAN an image's scripted coordinator talks through (the
// QEMU board has no CAN controller). The winch image (firmware/target_tests/winch_image_test.cc) runs the
// controller on them.
#pragma once

#include <cstdint>

#include "board/loopback_can.h"
#include "hal/clock.h"
#include "hal/watchdog.h"

namespace cdpr::board {

// SysTick interrupting once per period (25 MHz core clock on mps2-an386); Wait() sleeps in WFI, which
// QEMU with -icount ...,sleep=off skips in virtual time, so the run is fast and deterministic.
class SysTickControlTick final : public hal::ControlTick, public hal::Clock {
 public:
  // SysTick counts down from the reload value; in instructions under -icount shift=0, 40 per count.
  static std::uint32_t CounterNow();
  std::uint32_t reload() const { return reload_; }
  // Interrupts so far (the ISR increments it).
  static std::uint32_t Interrupts();

 private:
  hal::Status DoStart(std::int64_t period_ns) override;
  hal::Status DoWait(hal::Tick& tick) override;
  std::int64_t DoPeriodNs() const override { return period_ns_; }
  std::int64_t DoNowNs() const override;

  std::int64_t period_ns_ = 0;
  std::uint32_t reload_ = 0;
  std::uint32_t next_index_ = 0;
};

// The independent watchdog as an STM32 IWDG behaves: Feed() is one register write (here: the tick count
// of the feed), the count-down runs on its own clock (here: checked against SysTick interrupts).
class TickWatchdog final : public hal::Watchdog {
 public:
  // More than the timeout (in control ticks of 1 ms) since the last feed: a real one would have reset.
  bool Expired() const;

 private:
  hal::Status DoStart(std::uint32_t timeout_ms) override;
  hal::Status DoFeed() override;
  bool DoLastResetWasWatchdog() const override { return false; }

  bool started_ = false;
  std::uint32_t timeout_ticks_ = 0;
  std::uint32_t fed_at_tick_ = 0;
};

}  // namespace cdpr::board
