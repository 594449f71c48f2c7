#include "hal/host/system_clock.h"

#include <cerrno>
#include <ctime>

namespace cdpr::hal::host {
namespace {

std::int64_t MonotonicNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1000000000 + ts.tv_nsec;
}

}  // namespace

std::int64_t SteadyClock::DoNowNs() const { return MonotonicNs(); }

Status RealTimeControlTick::DoStart(std::int64_t period_ns) {
  period_ns_ = period_ns;
  start_ns_ = MonotonicNs();
  next_index_ = 0;
  started_ = true;
  return Status::kOk;
}

Status RealTimeControlTick::DoWait(Tick& tick) {
  if (!started_) return Status::kFailedPrecondition;
  const std::int64_t now = MonotonicNs();
  // Ticks whose time has passed while the caller was busy are missed, not delivered late.
  std::uint64_t due = next_index_;
  const std::int64_t due_time = start_ns_ + static_cast<std::int64_t>(due) * period_ns_;
  if (now > due_time) due = static_cast<std::uint64_t>((now - start_ns_ + period_ns_ - 1) / period_ns_);
  const std::int64_t wake = start_ns_ + static_cast<std::int64_t>(due) * period_ns_;
  timespec ts{};
  ts.tv_sec = wake / 1000000000;
  ts.tv_nsec = wake % 1000000000;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  tick.index = due;
  tick.time_ns = wake;
  tick.missed = static_cast<std::uint32_t>(due - next_index_);
  next_index_ = due + 1;
  return Status::kOk;
}

}  // namespace cdpr::hal::host
