// The host's real time: CLOCK_MONOTONIC, and a control tick that sleeps to absolute deadlines (no drift).
#pragma once

#include <cstdint>

#include "hal/clock.h"

namespace cdpr::hal::host {

class SteadyClock final : public Clock {
 private:
  std::int64_t DoNowNs() const override;
};

class RealTimeControlTick final : public ControlTick {
 private:
  Status DoStart(std::int64_t period_ns) override;
  Status DoWait(Tick& tick) override;
  std::int64_t DoPeriodNs() const override { return period_ns_; }

  SteadyClock clock_;
  std::int64_t period_ns_ = 0;
  std::int64_t start_ns_ = 0;
  std::uint64_t next_index_ = 0;
  bool started_ = false;
};

}  // namespace cdpr::hal::host
