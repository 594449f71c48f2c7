// The real-time programs' time: CLOCK_MONOTONIC in ns, absolute sleeps on it (clock_nanosleep TIMER_ABSTIME,
// so a late wake-up never shifts the schedule), and the process's scheduling: SCHED_FIFO and mlockall where the
// system permits them, each refusal said in words, never a failure.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cdpr::realtime {

std::int64_t MonotonicNs();

// Sleeps until CLOCK_MONOTONIC reads `deadline_ns` (returns at once when it is past), through signals.
void SleepUntilNs(std::int64_t deadline_ns);

// Asks for SCHED_FIFO at `priority` (1..99) and for every page locked in memory. One line per request: what
// was granted, or what was refused and why (the program then runs with the default scheduler or unlocked).
std::vector<std::string> EnterRealtime(int priority);

}  // namespace cdpr::realtime
