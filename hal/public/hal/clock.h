// Monotonic time and the periodic control tick. Time is an int64 count of nanoseconds since an arbitrary
// epoch (292 years of range), so durations subtract exactly; it never goes backwards.
// In the simulator, time is driven by the simulation (see hal/testing/manual_clock.h): the firmware cannot
// tell a lockstep run from a real-time one.
#pragma once

#include <cstdint>

#include "hal/status.h"

namespace cdpr::hal {

class Clock {
 public:
  std::int64_t NowNs() const { return DoNowNs(); }

 protected:
  // Never deleted through the interface (no heap): non-virtual, so no vtable references operator delete.
  ~Clock() = default;

 private:
  virtual std::int64_t DoNowNs() const = 0;
};

struct Tick {
  std::uint64_t index = 0;   // number of this tick since Start (0, 1, 2, ...); skipped ticks are counted
  std::int64_t time_ns = 0;  // the tick's nominal time on the tick's clock
  std::uint32_t missed = 0;  // ticks skipped since the previous Wait returned (deadline misses)
};

// The control loop's heartbeat: `while (tick.Wait(t) == Status::kOk) controller.Step(t);`.
class ControlTick {
 public:
  // Sets the period and starts counting from now. kInvalidArgument for period_ns <= 0.
  Status Start(std::int64_t period_ns) {
    if (period_ns <= 0) return Status::kInvalidArgument;
    return DoStart(period_ns);
  }

  // Blocks until the next tick. A tick that came and went while the caller was busy is not delivered
  // late: it is counted in `missed` and the wait ends at the next one. kFailedPrecondition before Start,
  // kUnavailable when the time source has stopped (the simulation ended).
  Status Wait(Tick& tick) { return DoWait(tick); }

  std::int64_t period_ns() const { return DoPeriodNs(); }

 protected:
  // Never deleted through the interface (no heap): non-virtual, so no vtable references operator delete.
  ~ControlTick() = default;

 private:
  virtual Status DoStart(std::int64_t period_ns) = 0;
  virtual Status DoWait(Tick& tick) = 0;
  virtual std::int64_t DoPeriodNs() const = 0;
};

}  // namespace cdpr::hal
