// The hal:: interfaces the mps2-an386 board provides to an image: SysTick as the control tick and the clock,
// an IWDG-like watchdog counted on it, and a loopback CAN an image's scripted coordinator talks through (the
// QEMU board has no CAN controller). The winch image (firmware/target_tests/winch_image_test.cc) runs the
// controller on them.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/can.h"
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

// Frames the controller sends go to `sent`; frames the coordinator script injects come out of Receive().
class LoopbackCan final : public hal::Can {
 public:
  static constexpr std::size_t kCapacity = 16;
  bool Inject(const hal::CanFrame& frame);
  bool TakeSent(hal::CanFrame& frame);
  std::uint32_t dropped() const { return dropped_; }

 private:
  struct Queue {
    hal::CanFrame frames[kCapacity];
    std::size_t head = 0;
    std::size_t count = 0;
    bool Push(const hal::CanFrame& f);
    bool Pop(hal::CanFrame& f);
  };
  hal::Status DoSend(const hal::CanFrame& frame) override;
  hal::Status DoReceive(hal::CanFrame& frame) override;
  hal::Status DoPoll(std::int64_t) override {
    return rx_.count > 0 ? hal::Status::kOk : hal::Status::kDeadlineExceeded;
  }
  hal::Status DoSetFilters(const hal::CanFilter* filters, std::size_t count) override;
  hal::CanBusStatus DoGetBusStatus() const override;
  bool DoSupportsFd() const override { return false; }

  Queue rx_;
  Queue tx_;
  hal::CanFilter filters_[8] = {};
  std::size_t filter_count_ = 0;
  std::uint32_t dropped_ = 0;
};

}  // namespace cdpr::board
