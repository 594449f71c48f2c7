// A watchdog on a hal::Clock (the simulated winch's lockstep clock): Expired() tells whether the controller
// fed it in time, where a real one would have reset the MCU. hal/testing's FakeWatchdog is this class.
#pragma once

#include <cstdint>

#include "hal/clock.h"
#include "hal/watchdog.h"

namespace cdpr::hal::sim {

class ClockWatchdog final : public Watchdog {
 public:
  explicit ClockWatchdog(const Clock& clock, bool last_reset_was_watchdog = false)
      : clock_(clock), last_reset_was_watchdog_(last_reset_was_watchdog) {}

  bool started() const { return started_; }
  std::uint32_t feed_count() const { return feed_count_; }
  // True when more than the timeout has passed since the last feed (a real one would have reset the MCU).
  bool Expired() const { return started_ && clock_.NowNs() - last_feed_ns_ > timeout_ns_; }

 private:
  Status DoStart(std::uint32_t timeout_ms) final {
    if (started_) return Status::kFailedPrecondition;
    timeout_ns_ = std::int64_t{timeout_ms} * 1000000;
    last_feed_ns_ = clock_.NowNs();
    started_ = true;
    return Status::kOk;
  }
  Status DoFeed() final {
    if (!started_) return Status::kFailedPrecondition;
    last_feed_ns_ = clock_.NowNs();
    ++feed_count_;
    return Status::kOk;
  }
  bool DoLastResetWasWatchdog() const final { return last_reset_was_watchdog_; }

  const Clock& clock_;
  bool last_reset_was_watchdog_;
  bool started_ = false;
  std::int64_t timeout_ns_ = 0;
  std::int64_t last_feed_ns_ = 0;
  std::uint32_t feed_count_ = 0;
};

}  // namespace cdpr::hal::sim
