#include "board/hal_backend.h"

#include <cstddef>
#include <cstring>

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

namespace {

// A frame's header and its `size` data bytes, as a CAN controller's mailbox holds it: a whole-struct copy
// is an 88-byte memcpy, one byte at a time in newlib-nano, for at most 8 bytes of payload. A classic
// frame is the first 32 bytes of the struct (header, timestamp, 8 data bytes): one inlined block copy.
void CopyFrame(const hal::CanFrame& from, hal::CanFrame& to) {
  constexpr std::size_t kClassicPart = offsetof(hal::CanFrame, data) + hal::kMaxClassicDataBytes;
  if (from.size <= hal::kMaxClassicDataBytes) {
    std::memcpy(static_cast<void*>(&to), &from, kClassicPart);  // trivially copyable: a byte copy is a copy
  } else {
    std::memcpy(static_cast<void*>(&to), &from, offsetof(hal::CanFrame, data));
    for (std::size_t i = 0; i < from.size && i < to.data.size(); ++i) to.data[i] = from.data[i];
  }
}

}  // namespace

bool LoopbackCan::Queue::Push(const hal::CanFrame& f) {
  if (count == kCapacity) return false;
  CopyFrame(f, frames[(head + count) % kCapacity]);
  ++count;
  return true;
}

bool LoopbackCan::Queue::Pop(hal::CanFrame& f) {
  if (count == 0) return false;
  CopyFrame(frames[head], f);
  head = (head + 1) % kCapacity;
  --count;
  return true;
}

bool LoopbackCan::Inject(const hal::CanFrame& frame) {
  if (!hal::FilterAccepts(filters_, filter_count_, frame)) return false;
  if (!rx_.Push(frame)) {
    ++dropped_;
    return false;
  }
  return true;
}

bool LoopbackCan::TakeSent(hal::CanFrame& frame) { return tx_.Pop(frame); }

hal::Status LoopbackCan::DoSend(const hal::CanFrame& frame) {
  if (!tx_.Push(frame)) {
    ++dropped_;
    return hal::Status::kResourceExhausted;
  }
  return hal::Status::kOk;
}

hal::Status LoopbackCan::DoReceive(hal::CanFrame& frame) {
  return rx_.Pop(frame) ? hal::Status::kOk : hal::Status::kUnavailable;
}

hal::Status LoopbackCan::DoSetFilters(const hal::CanFilter* filters, std::size_t count) {
  if (count > sizeof(filters_) / sizeof(filters_[0])) return hal::Status::kResourceExhausted;
  for (std::size_t i = 0; i < count; ++i) filters_[i] = filters[i];
  filter_count_ = count;
  return hal::Status::kOk;
}

hal::CanBusStatus LoopbackCan::DoGetBusStatus() const {
  hal::CanBusStatus s;
  s.state = hal::CanBusState::kErrorActive;
  s.tx_dropped_count = dropped_;
  return s;
}

}  // namespace cdpr::board
