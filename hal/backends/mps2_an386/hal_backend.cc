#include "board/hal_backend.h"

namespace cdpr::board {
namespace {

// ARMv7-M System Timer (ARM DDI 0403, B3.3).
struct SysTickRegisters {
  volatile std::uint32_t csr;
  volatile std::uint32_t rvr;
  volatile std::uint32_t cvr;
  volatile std::uint32_t calib;
};
SysTickRegisters& SysTick() { return *reinterpret_cast<SysTickRegisters*>(0xE000E010u); }
constexpr std::uint32_t kEnable = 1u << 0;
constexpr std::uint32_t kInterrupt = 1u << 1;
constexpr std::uint32_t kProcessorClock = 1u << 2;
constexpr std::int64_t kCoreHz = 25'000'000;
constexpr std::int64_t kNsPerCount = 1'000'000'000 / kCoreHz;

volatile std::uint32_t g_interrupts = 0;

}  // namespace
}  // namespace cdpr::board

extern "C" void SysTick_Handler() { cdpr::board::g_interrupts = cdpr::board::g_interrupts + 1; }

namespace cdpr::board {

std::uint32_t SysTickControlTick::CounterNow() { return SysTick().cvr; }
std::uint32_t SysTickControlTick::Interrupts() { return g_interrupts; }

hal::Status SysTickControlTick::DoStart(std::int64_t period_ns) {
  const std::int64_t counts = period_ns / kNsPerCount;
  if (counts < 2 || counts > 0x00FFFFFF) return hal::Status::kOutOfRange;
  period_ns_ = period_ns;
  reload_ = static_cast<std::uint32_t>(counts - 1);
  SysTick().csr = 0;
  SysTick().rvr = reload_;
  SysTick().cvr = 0;
  g_interrupts = 0;
  next_index_ = 0;
  SysTick().csr = kEnable | kInterrupt | kProcessorClock;
  return hal::Status::kOk;
}

hal::Status SysTickControlTick::DoWait(hal::Tick& tick) {
  if (reload_ == 0) return hal::Status::kFailedPrecondition;
  while (g_interrupts < next_index_ + 1) __asm volatile("wfi");
  const std::uint32_t index = g_interrupts - 1;  // the tick that just came
  tick.missed = index - next_index_;
  tick.index = index;
  tick.time_ns = static_cast<std::int64_t>(index + 1) * period_ns_;
  next_index_ = index + 1;
  return hal::Status::kOk;
}

std::int64_t SysTickControlTick::DoNowNs() const {
  // Interrupt count and counter read consistently: retry when a tick came in between.
  std::uint32_t before = 0;
  std::uint32_t counter = 0;
  do {
    before = g_interrupts;
    counter = SysTick().cvr;
  } while (before != g_interrupts);
  return static_cast<std::int64_t>(before) * period_ns_ + static_cast<std::int64_t>(reload_ - counter) * kNsPerCount;
}

hal::Status TickWatchdog::DoStart(std::uint32_t timeout_ms) {
  if (started_) return hal::Status::kFailedPrecondition;
  timeout_ticks_ = timeout_ms;  // SysTick at the 1 kHz control rate: one tick per millisecond
  fed_at_tick_ = g_interrupts;
  started_ = true;
  return hal::Status::kOk;
}

hal::Status TickWatchdog::DoFeed() {
  if (!started_) return hal::Status::kFailedPrecondition;
  fed_at_tick_ = g_interrupts;
  return hal::Status::kOk;
}

bool TickWatchdog::Expired() const { return started_ && g_interrupts - fed_at_tick_ > timeout_ticks_; }

}  // namespace cdpr::board
