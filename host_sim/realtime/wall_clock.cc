#include "realtime/wall_clock.h"

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <cstring>

namespace cdpr::realtime {

namespace {

double time_scale = 1.0;

}  // namespace

bool SetTimeScale(double wall_s_per_s) {
  if (!(wall_s_per_s >= 1.0 && wall_s_per_s <= 100.0)) return false;
  time_scale = wall_s_per_s;
  return true;
}

double TimeScale() { return time_scale; }

std::int64_t MonotonicNs() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  const std::int64_t wall_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
  return time_scale == 1.0 ? wall_ns : static_cast<std::int64_t>(static_cast<long double>(wall_ns) / time_scale);
}

void SleepUntilNs(std::int64_t deadline_ns) {
  const std::int64_t wall_ns =
      time_scale == 1.0 ? deadline_ns : static_cast<std::int64_t>(static_cast<long double>(deadline_ns) * time_scale);
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(wall_ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(wall_ns % 1'000'000'000);
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

std::vector<std::string> EnterRealtime(int priority) {
  std::vector<std::string> notes;
  sched_param param{};
  param.sched_priority = priority;
  if (::sched_setscheduler(0, SCHED_FIFO, &param) == 0) {
    notes.push_back("SCHED_FIFO priority " + std::to_string(priority));
  } else {
    notes.push_back(std::string("SCHED_FIFO refused (") + std::strerror(errno) +
                    "): running with the default scheduler, so other load delays the exchange");
  }
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    notes.push_back("memory locked (mlockall)");
  } else {
    notes.push_back(std::string("mlockall refused (") + std::strerror(errno) +
                    "): pages may be swapped out, a page fault delays the exchange");
  }
  return notes;
}

}  // namespace cdpr::realtime
