// The coordinator's timing over a run: the period between successive exchanges as measured on CLOCK_MONOTONIC
// (p50, p99, max), the deadline misses (an exchange whose work ended after the next exchange was due) and the
// late frames (a winch's feedback that arrived after the next Sync had gone out: it answers an older Sync).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cdpr::realtime {

struct TimingFigures {
  std::uint64_t exchanges = 0;
  double period_p50_ms = 0, period_p99_ms = 0, period_max_ms = 0;
  double work_max_ms = 0;  // wake-up to the end of the exchange's work
  std::uint64_t deadline_misses = 0;
  std::uint64_t late_frames = 0;
};

class ExchangeTiming {
 public:
  // One exchange: woken at `wake_ns`, its work done at `done_ns`, the next exchange due at `next_due_ns`.
  void Exchange(std::int64_t wake_ns, std::int64_t done_ns, std::int64_t next_due_ns);
  void LateFrame() { ++late_frames_; }

  // The nearest-rank percentiles of the periods recorded so far.
  TimingFigures Figures() const;

 private:
  std::vector<std::int64_t> periods_ns_;
  std::int64_t last_wake_ns_ = -1;
  std::int64_t work_max_ns_ = 0;
  std::uint64_t exchanges_ = 0, misses_ = 0, late_frames_ = 0;
};

// "exchange period p50 4.000 ms, p99 ... " for the summary.
std::string TimingText(const TimingFigures& t, double nominal_period_ms);
std::string TimingJson(const TimingFigures& t);

}  // namespace cdpr::realtime
