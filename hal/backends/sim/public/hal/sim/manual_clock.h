// A clock and control tick driven by their owner, not by hardware: the simulator's lockstep time (every
// node's clock is set by the simulation each tick) and, through hal/testing, the unit tests' fake time.
// Nothing here blocks, so a whole run is deterministic.
#pragma once

#include <cstdint>

#include "hal/clock.h"

namespace cdpr::hal::sim {

class ManualClock final : public Clock {
 public:
  explicit ManualClock(std::int64_t start_ns = 0) : now_ns_(start_ns) {}
  // Time never goes backwards: a step to the past is ignored.
  void SetNowNs(std::int64_t now_ns) {
    if (now_ns > now_ns_) now_ns_ = now_ns;
  }
  void AdvanceNs(std::int64_t delta_ns) {
    if (delta_ns > 0) now_ns_ += delta_ns;
  }

 private:
  std::int64_t DoNowNs() const override { return now_ns_; }
  std::int64_t now_ns_;
};

// Wait() moves the clock to the next tick instead of sleeping: each call is one control period of
// simulated time. A test that lets the clock run past ticks (AdvanceNs) sees them as missed.
// After Stop(), Wait() returns kUnavailable (the end of a simulation).
class ManualControlTick final : public ControlTick {
 public:
  explicit ManualControlTick(ManualClock& clock) : clock_(clock) {}
  void Stop() { stopped_ = true; }

 private:
  Status DoStart(std::int64_t period_ns) override {
    period_ns_ = period_ns;
    start_ns_ = clock_.NowNs();
    next_index_ = 0;
    started_ = true;
    return Status::kOk;
  }
  Status DoWait(Tick& tick) override {
    if (!started_) return Status::kFailedPrecondition;
    if (stopped_) return Status::kUnavailable;
    // The first tick not yet in the past (a tick exactly now is still on time).
    const std::int64_t elapsed = clock_.NowNs() - start_ns_;
    std::uint64_t due = static_cast<std::uint64_t>((elapsed + period_ns_ - 1) / period_ns_);
    if (due < next_index_) due = next_index_;
    tick.missed = static_cast<std::uint32_t>(due - next_index_);
    tick.index = due;
    tick.time_ns = start_ns_ + static_cast<std::int64_t>(due) * period_ns_;
    clock_.SetNowNs(tick.time_ns);
    next_index_ = due + 1;
    return Status::kOk;
  }
  std::int64_t DoPeriodNs() const override { return period_ns_; }

  ManualClock& clock_;
  std::int64_t period_ns_ = 0;
  std::int64_t start_ns_ = 0;
  std::uint64_t next_index_ = 0;
  bool started_ = false;
  bool stopped_ = false;
};

}  // namespace cdpr::hal::sim
