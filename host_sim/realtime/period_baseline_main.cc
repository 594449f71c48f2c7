// realtime_period_baseline: the coordinator's 4 ms loop with no work in it (the same scheduling, the same
// absolute sleeps on the same clock, the same timing figures), to run beside the coordinator: a deadline miss
// in both at once is the machine's, not the coordinator's (docs/realtime.md, "Timing measured").
#include <cstdio>
#include <cstdlib>
#include <string>

#include "realtime/exchange_timing.h"
#include "realtime/wall_clock.h"

namespace {

int Usage(const std::string& why) {
  std::fprintf(stderr, "realtime_period_baseline: %s\nusage: realtime_period_baseline --duration S [--rt-priority P]\n",
               why.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  double duration_s = 0;
  long priority = 50;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const std::string v = i + 1 < argc ? argv[i + 1] : "";
    char* end = nullptr;
    if (a == "--duration" && i + 1 < argc) {
      duration_s = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != 0 || !(duration_s > 0 && duration_s <= 3600)) {
        return Usage("--duration '" + v + "': expected (0, 3600] s");
      }
      ++i;
    } else if (a == "--rt-priority" && i + 1 < argc) {
      priority = std::strtol(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != 0 || priority < 1 || priority > 99) {
        return Usage("--rt-priority '" + v + "': expected 1..99");
      }
      ++i;
    } else {
      return Usage("unknown option or missing value: '" + a + "'");
    }
  }
  if (duration_s <= 0) return Usage("--duration is required");
  for (const std::string& note : cdpr::realtime::EnterRealtime(static_cast<int>(priority))) {
    std::fprintf(stderr, "realtime_period_baseline: %s\n", note.c_str());
  }
  constexpr std::int64_t kPeriodNs = 4'000'000;
  cdpr::realtime::ExchangeTiming timing;
  const std::int64_t t0 = cdpr::realtime::MonotonicNs();
  const std::int64_t end_ns = t0 + static_cast<std::int64_t>(duration_s * 1e9);
  for (std::int64_t due = t0; due < end_ns;) {
    cdpr::realtime::SleepUntilNs(due);
    const std::int64_t wake = cdpr::realtime::MonotonicNs();
    const std::int64_t done = cdpr::realtime::MonotonicNs();
    // As the coordinator's loop: the miss counted against the next due time, the missed ones then skipped.
    due += kPeriodNs;
    timing.Exchange(wake, done, due);
    while (due <= done) due += kPeriodNs;
  }
  std::printf("%s\n", cdpr::realtime::TimingJson(timing.Figures()).c_str());
  return 0;
}
