// When a faulted run has shown enough to end (FaultSchedule::RunOver), at the edges of each rule, and what a
// scheduled recovery adds to the run's length.
#include "sim/fault_schedule.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace cdpr::sim {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

FaultPlan KilledAndRestarted() {
  FaultPlan p;
  p.kill_node = 3;
  p.kill_at_ns = 4 * kS;
  p.restart_after_ns = 2 * kS;
  return p;
}

TEST(FaultScheduleRunOver, WithoutAFaultARunIsNotOver) {
  const FaultSchedule f(FaultPlan{});
  EXPECT_FALSE(f.RunOver(100 * kS, FaultSchedule::Stops{}));
}

TEST(FaultScheduleRunOver, AFaultWithoutARecoveryEndsTheRunOneSecondLater) {
  const FaultSchedule f(FaultPlan{});
  const FaultSchedule::Stops stops{5 * kS, 5 * kS, -1, -1};
  EXPECT_FALSE(f.RunOver(6 * kS - 1, stops));
  EXPECT_TRUE(f.RunOver(6 * kS, stops));
}

TEST(FaultScheduleRunOver, ARecoveryThatRejoinedButDidNotResumeEndsTwoSecondsAfterTheRejoin) {
  const FaultSchedule f(KilledAndRestarted());
  const FaultSchedule::Stops stops{4 * kS + 28'000'000, 4 * kS + 28'000'000, 7 * kS, -1};
  EXPECT_FALSE(f.RunOver(9 * kS - 1, stops));
  EXPECT_TRUE(f.RunOver(9 * kS, stops));
}

TEST(FaultScheduleRunOver, ARecoveryThatNeverRejoinsEndsTenSecondsAfterTheWinchIsBack) {
  const FaultSchedule f(KilledAndRestarted());
  const FaultSchedule::Stops stops{4 * kS + 28'000'000, 4 * kS + 28'000'000, -1, -1};
  EXPECT_FALSE(f.RunOver(16 * kS - 1, stops));  // back at 6 s
  EXPECT_TRUE(f.RunOver(16 * kS, stops));
}

TEST(FaultScheduleRunOver, AResumedRunEndsOnlyOneSecondAfterAFaultAfterTheResume) {
  const FaultSchedule f(KilledAndRestarted());
  FaultSchedule::Stops stops{4 * kS + 28'000'000, 4 * kS + 28'000'000, 7 * kS, 7 * kS + 4'000'000};
  EXPECT_FALSE(f.RunOver(100 * kS, stops));  // the trajectory's own end ends it
  stops.last_fault_ns = 20 * kS;
  EXPECT_FALSE(f.RunOver(21 * kS - 1, stops));
  EXPECT_TRUE(f.RunOver(21 * kS, stops));
}

TEST(FaultScheduleRecoveryAllowance, IsTheTimeDownTenSecondsAndHalfTheRamp) {
  EXPECT_EQ(FaultSchedule(FaultPlan{}).recovery_allowance_ns(4.0), 0);
  EXPECT_EQ(FaultSchedule(KilledAndRestarted()).recovery_allowance_ns(4.0), 2 * kS + 10 * kS + 2 * kS);
  FaultPlan bus_off;
  bus_off.bus_off_node = 2;
  bus_off.bus_off_at_ns = kS;
  bus_off.bus_off_length_ns = 300'000'000;
  EXPECT_EQ(FaultSchedule(bus_off).recovery_allowance_ns(0.0), 300'000'000 + 10 * kS);
}

}  // namespace
}  // namespace cdpr::sim
