#include "realtime/exchange_timing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cdpr::realtime {
namespace {

// Nearest rank: the smallest value with at least p of the values at or below it.
double PercentileMs(std::vector<std::int64_t> sorted, double p) {
  if (sorted.empty()) return 0;
  std::sort(sorted.begin(), sorted.end());
  const double rank = std::ceil(p * static_cast<double>(sorted.size()));
  const std::size_t index = rank < 1 ? 0 : static_cast<std::size_t>(rank) - 1;
  return static_cast<double>(sorted[std::min(index, sorted.size() - 1)]) * 1e-6;
}

}  // namespace

void ExchangeTiming::Exchange(std::int64_t wake_ns, std::int64_t done_ns, std::int64_t next_due_ns) {
  if (last_wake_ns_ >= 0) periods_ns_.push_back(wake_ns - last_wake_ns_);
  last_wake_ns_ = wake_ns;
  work_max_ns_ = std::max(work_max_ns_, done_ns - wake_ns);
  if (done_ns > next_due_ns) ++misses_;
  ++exchanges_;
}

TimingFigures ExchangeTiming::Figures() const {
  TimingFigures t;
  t.exchanges = exchanges_;
  t.period_p50_ms = PercentileMs(periods_ns_, 0.50);
  t.period_p99_ms = PercentileMs(periods_ns_, 0.99);
  t.period_max_ms =
      periods_ns_.empty() ? 0 : static_cast<double>(*std::max_element(periods_ns_.begin(), periods_ns_.end())) * 1e-6;
  t.work_max_ms = static_cast<double>(work_max_ns_) * 1e-6;
  t.deadline_misses = misses_;
  t.late_frames = late_frames_;
  return t;
}

std::string TimingText(const TimingFigures& t, double nominal_period_ms) {
  char text[400];
  std::snprintf(text, sizeof text,
                "timing: %llu exchanges, period p50 %.3f ms, p99 %.3f ms, max %.3f ms (nominal %.3f ms); work max "
                "%.3f ms; deadline misses %llu; late frames %llu\n",
                static_cast<unsigned long long>(t.exchanges), t.period_p50_ms, t.period_p99_ms, t.period_max_ms,
                nominal_period_ms, t.work_max_ms, static_cast<unsigned long long>(t.deadline_misses),
                static_cast<unsigned long long>(t.late_frames));
  return text;
}

std::string TimingJson(const TimingFigures& t) {
  char text[400];
  std::snprintf(text, sizeof text,
                "{\"exchanges\": %llu, \"period_p50_ms\": %.4f, \"period_p99_ms\": %.4f, \"period_max_ms\": %.4f, "
                "\"work_max_ms\": %.4f, \"deadline_misses\": %llu, \"late_frames\": %llu}",
                static_cast<unsigned long long>(t.exchanges), t.period_p50_ms, t.period_p99_ms, t.period_max_ms,
                t.work_max_ms, static_cast<unsigned long long>(t.deadline_misses),
                static_cast<unsigned long long>(t.late_frames));
  return text;
}

}  // namespace cdpr::realtime
