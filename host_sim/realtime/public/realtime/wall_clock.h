// The real-time programs' time: CLOCK_MONOTONIC in ns, absolute sleeps on it (clock_nanosleep TIMER_ABSTIME,
// so a late wake-up never shifts the schedule), and the process's scheduling: SCHED_FIFO and mlockall where the
// system permits them, each refusal said in words, never a failure.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cdpr::realtime {

// The programs' time runs `wall_s_per_s` times slower than CLOCK_MONOTONIC (1, the default: real time). A
// machine too slow for the protocol's 4 ms (the test VM under QEMU's TCG, 7x too slow) runs both programs
// unchanged at a slower clock: every period, timeout and timing figure is then in the protocol's time, and
// only the wall time stretches. Set once, before the first reading; false (and unchanged) outside 1..100.
[[nodiscard]] bool SetTimeScale(double wall_s_per_s);
double TimeScale();

// CLOCK_MONOTONIC in ns, divided by the time scale.
std::int64_t MonotonicNs();

// Sleeps until MonotonicNs() reads `deadline_ns` (returns at once when it is past), through signals.
void SleepUntilNs(std::int64_t deadline_ns);

// Asks for SCHED_FIFO at `priority` (1..99) and for every page locked in memory. One line per request: what
// was granted, or what was refused and why (the program then runs with the default scheduler or unlocked).
std::vector<std::string> EnterRealtime(int priority);

}  // namespace cdpr::realtime
