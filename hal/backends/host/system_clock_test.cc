#include "hal/host/system_clock.h"

#include <gtest/gtest.h>

namespace cdpr::hal::host {
namespace {

TEST(SteadyClock, NeverGoesBackwards) {
  SteadyClock clock;
  std::int64_t last = clock.NowNs();
  for (int i = 0; i < 1000; ++i) {
    const std::int64_t now = clock.NowNs();
    ASSERT_GE(now, last);
    last = now;
  }
}

TEST(RealTimeControlTick, TicksAreOnThePeriodGridAndNotBeforeTheirTime) {
  RealTimeControlTick tick;
  SteadyClock clock;
  Tick t;
  EXPECT_EQ(tick.Wait(t), Status::kFailedPrecondition);
  ASSERT_EQ(tick.Start(200000), Status::kOk);
  Tick first;
  ASSERT_EQ(tick.Wait(first), Status::kOk);
  for (int i = 0; i < 5; ++i) {
    ASSERT_EQ(tick.Wait(t), Status::kOk);
    EXPECT_GE(clock.NowNs(), t.time_ns);  // never wakes early
    EXPECT_EQ((t.time_ns - first.time_ns) % 200000, 0);
    EXPECT_GT(t.index, first.index);
  }
}

}  // namespace
}  // namespace cdpr::hal::host
