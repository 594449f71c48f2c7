#include "realtime/exchange_timing.h"

#include <gtest/gtest.h>

namespace cdpr::realtime {
namespace {

// 101 wake-ups 4 ms apart but for one 9 ms gap and one 5 ms gap: 100 periods, 98 of 4 ms. Nearest rank:
// p50 is the 50th smallest (4 ms), p99 the 99th (5 ms), the max 9 ms.
TEST(ExchangeTimingTest, PercentilesAreTheNearestRankOfThePeriods) {
  ExchangeTiming timing;
  std::int64_t wake = 0;
  for (int k = 0; k <= 100; ++k) {
    timing.Exchange(wake, wake + 100'000, wake + 4'000'000);
    wake += k == 10 ? 9'000'000 : k == 20 ? 5'000'000 : 4'000'000;
  }
  const TimingFigures f = timing.Figures();
  EXPECT_EQ(f.exchanges, 101u);
  EXPECT_DOUBLE_EQ(f.period_p50_ms, 4.0);
  EXPECT_DOUBLE_EQ(f.period_p99_ms, 5.0);
  EXPECT_DOUBLE_EQ(f.period_max_ms, 9.0);
  EXPECT_DOUBLE_EQ(f.work_max_ms, 0.1);
  EXPECT_EQ(f.deadline_misses, 0u);
}

// A miss is work that ends after the next exchange is due: at the due time exactly is in time, 1 ns after late.
TEST(ExchangeTimingTest, DeadlineMissAtItsEdge) {
  ExchangeTiming timing;
  timing.Exchange(0, 4'000'000, 4'000'000);
  EXPECT_EQ(timing.Figures().deadline_misses, 0u);
  timing.Exchange(4'000'000, 8'000'001, 8'000'000);
  EXPECT_EQ(timing.Figures().deadline_misses, 1u);
  timing.LateFrame();
  EXPECT_EQ(timing.Figures().late_frames, 1u);
}

TEST(ExchangeTimingTest, NoExchangeGivesZerosNotGarbage) {
  const TimingFigures f = ExchangeTiming().Figures();
  EXPECT_EQ(f.exchanges, 0u);
  EXPECT_EQ(f.period_p99_ms, 0.0);
  EXPECT_EQ(f.period_max_ms, 0.0);
}

}  // namespace
}  // namespace cdpr::realtime
