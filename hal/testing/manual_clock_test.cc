#include "hal/testing/manual_clock.h"

#include <gtest/gtest.h>

namespace cdpr::hal::testing {
namespace {

TEST(ManualClock, NeverGoesBackwards) {
  ManualClock clock(100);
  clock.SetNowNs(50);
  EXPECT_EQ(clock.NowNs(), 100);
  clock.AdvanceNs(-10);
  EXPECT_EQ(clock.NowNs(), 100);
  clock.AdvanceNs(25);
  EXPECT_EQ(clock.NowNs(), 125);
}

TEST(ManualControlTick, EachWaitIsOnePeriodOfSimulatedTime) {
  ManualClock clock(0);
  ManualControlTick tick(clock);
  Tick t;
  EXPECT_EQ(tick.Wait(t), Status::kFailedPrecondition);
  EXPECT_EQ(tick.Start(0), Status::kInvalidArgument);
  ASSERT_EQ(tick.Start(1000000), Status::kOk);
  for (std::uint64_t i = 0; i < 3; ++i) {
    ASSERT_EQ(tick.Wait(t), Status::kOk);
    EXPECT_EQ(t.index, i);
    EXPECT_EQ(t.time_ns, static_cast<std::int64_t>(i) * 1000000);
    EXPECT_EQ(t.missed, 0u);
    EXPECT_EQ(clock.NowNs(), t.time_ns);
  }
}

TEST(ManualControlTick, TimePastTicksCountsThemAsMissed) {
  ManualClock clock(0);
  ManualControlTick tick(clock);
  ASSERT_EQ(tick.Start(1000), Status::kOk);
  Tick t;
  ASSERT_EQ(tick.Wait(t), Status::kOk);  // tick 0 at 0
  clock.AdvanceNs(3500);                 // the step took 3.5 periods: ticks 1, 2, 3 are gone
  ASSERT_EQ(tick.Wait(t), Status::kOk);
  EXPECT_EQ(t.index, 4u);
  EXPECT_EQ(t.missed, 3u);
  EXPECT_EQ(t.time_ns, 4000);
}

TEST(ManualControlTick, StopEndsTheLoop) {
  ManualClock clock;
  ManualControlTick tick(clock);
  ASSERT_EQ(tick.Start(10), Status::kOk);
  tick.Stop();
  Tick t;
  EXPECT_EQ(tick.Wait(t), Status::kUnavailable);
}

}  // namespace
}  // namespace cdpr::hal::testing
