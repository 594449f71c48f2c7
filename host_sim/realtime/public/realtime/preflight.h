// Before any motion: every winch of the robot present on the bus (a heartbeat from each node), then each
// winch's parameters read back over CAN (docs/protocol.md's ParameterRequest read) and compared with the
// configuration the robot file and the scenario give it. Nothing is written and nothing moves.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "hal/can.h"
#include "winch/config.h"

namespace cdpr::realtime {

struct PreflightOptions {
  std::int64_t presence_timeout_ns = 3'000'000'000;  // every winch heard within this
  std::int64_t answer_timeout_ns = 100'000'000;      // a read unanswered this long is sent again
  int max_sends = 3;                                 // then the winch is reported as not answering
  std::int64_t poll_period_ns = 2'000'000;
};

struct PreflightResult {
  bool ok = false;
  std::vector<int> missing_nodes;       // no heartbeat within presence_timeout_ns
  std::vector<std::string> mismatches;  // "winch 3 drum_radius_m: read 0.2, robot file 0.25"
  std::vector<std::string> unanswered;  // "winch 3 drum_radius_m: no answer after 3 reads"
  int parameters_compared = 0;
  std::string Describe() const;  // one line per problem, or "every winch present, N parameters match"
};

// The keys compared: every parameter of winch/config.h's table but the drum's encoder offset
// (length_at_zero_count_m, the drum's own state, not the robot file's).
std::vector<protocol::ParameterKey> ComparedKeys();

// `expected[i]` is node i + 1's configuration. `now_ns` reads the clock, `sleep_until_ns` waits on it (the
// real-time programs pass CLOCK_MONOTONIC; a test a fake).
PreflightResult RunPreflight(hal::Can& can, const std::vector<winch::WinchConfig>& expected,
                             const PreflightOptions& options, const std::function<std::int64_t()>& now_ns,
                             const std::function<void(std::int64_t)>& sleep_until_ns);

}  // namespace cdpr::realtime
