// sim::FaultyCan (sim/fault_bus.h), the bus-fault layer every whole-run fault test relies on, alone: a fake
// inner bus and a manual clock, so each fault's window, delay, order and count is checked at its edges.
#include "sim/fault_bus.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "hal/testing/fake_can.h"
#include "hal/testing/manual_clock.h"

namespace cdpr::sim {
namespace {

hal::CanFrame Numbered(std::uint8_t n) {
  hal::CanFrame f;
  f.id = 0x181;
  f.size = 8;
  f.data[0] = n;
  return f;
}

// The numbers of the frames the inner bus got, in order.
std::vector<int> Delivered(hal::testing::FakeCan& inner) {
  std::vector<int> out;
  hal::CanFrame f;
  while (inner.sent().Pop(f)) out.push_back(f.data[0]);
  return out;
}

// The inner bus, the clock and the faults of one test; each test builds its FaultyCan once the spec is set.
class FaultyCanTest : public ::testing::Test {
 protected:
  hal::testing::FakeCan inner;
  hal::testing::ManualClock clock;
  BusFaultSpec spec;
};

TEST_F(FaultyCanTest, WithoutFaultsEveryFrameGoesOnTheWireAtOnce) {
  FaultyCan can(inner, clock, spec, 1);
  EXPECT_FALSE(spec.any());
  for (std::uint8_t n = 0; n < 3; ++n) ASSERT_EQ(can.Send(Numbered(n)), hal::Status::kOk);
  EXPECT_EQ(Delivered(inner), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(can.meter().frames, 3u);
  EXPECT_GT(can.meter().nominal_bits, 3u * 64u);  // at least the 8 data bytes of each
  EXPECT_EQ(can.meter().dropped, 0u);
  EXPECT_EQ(can.pending(), 0u);
}

TEST_F(FaultyCanTest, ABurstLosesExactlyTheFramesInsideItsWindow) {
  // Window [1000, 1500) ns: 999 passes, 1000 and 1499 are lost, 1500 passes.
  spec.burst_from_ns = 1000;
  spec.burst_length_ns = 500;
  EXPECT_TRUE(spec.any());
  FaultyCan can(inner, clock, spec, 1);
  const std::int64_t times[] = {999, 1000, 1499, 1500};
  for (std::uint8_t n = 0; n < 4; ++n) {
    clock.SetNowNs(times[n]);
    ASSERT_EQ(can.Send(Numbered(n)), hal::Status::kOk);  // the sender never knows
  }
  EXPECT_EQ(Delivered(inner), (std::vector<int>{0, 3}));
  EXPECT_EQ(can.meter().dropped, 2u);
  EXPECT_EQ(can.meter().frames, 2u);
}

TEST_F(FaultyCanTest, ADelayedFrameGoesOutAtTheFlushOnItsDueTime) {
  clock.SetNowNs(5000);
  spec.delay_ns = 100;
  FaultyCan can(inner, clock, spec, 1);
  ASSERT_EQ(can.Send(Numbered(7)), hal::Status::kOk);
  EXPECT_EQ(can.pending(), 1u);
  clock.SetNowNs(5099);
  can.Flush();
  EXPECT_TRUE(Delivered(inner).empty());
  clock.SetNowNs(5100);
  can.Flush();
  EXPECT_EQ(Delivered(inner), (std::vector<int>{7}));
  EXPECT_EQ(can.pending(), 0u);
  EXPECT_EQ(can.meter().frames, 1u);
}

TEST_F(FaultyCanTest, JitterDelaysButNeverReordersOneSendersFrames) {
  // Jitter up to 10 ms on frames sent 1 us apart: a later frame drawn earlier waits for the one before it
  // (a FIFO released from its front). The frames do wait: 100 uniform draws of [0, 10) ms leave fewer than 25
  // out by 1 ms (expected 10), and the last one not before 9 ms (the largest of 100 draws is below 9 ms with
  // probability 0.9^100).
  spec.jitter_ns = 10'000'000;
  FaultyCan can(inner, clock, spec, 3);
  std::vector<int> sent;
  for (std::uint8_t n = 0; n < 100; ++n) {
    clock.SetNowNs(std::int64_t{n} * 1000);
    ASSERT_EQ(can.Send(Numbered(n)), hal::Status::kOk);
    sent.push_back(n);
  }
  std::vector<int> delivered;
  std::size_t by_1ms = 0;
  std::int64_t last_out_ns = 0;
  for (std::int64_t t = 100'000; t <= 10'200'000; t += 100'000) {
    clock.SetNowNs(t);
    can.Flush();
    for (int n : Delivered(inner)) {
      delivered.push_back(n);
      last_out_ns = t;
    }
    if (t == 1'000'000) by_1ms = delivered.size();
  }
  EXPECT_EQ(delivered, sent);
  EXPECT_LT(by_1ms, 25u);
  EXPECT_GE(last_out_ns, 9'000'000);
}

TEST_F(FaultyCanTest, DuplicatesAreSentTwiceAndCounted) {
  spec.duplicate_probability = 1.0;
  FaultyCan can(inner, clock, spec, 1);
  ASSERT_EQ(can.Send(Numbered(1)), hal::Status::kOk);
  ASSERT_EQ(can.Send(Numbered(2)), hal::Status::kOk);
  EXPECT_EQ(Delivered(inner), (std::vector<int>{1, 1, 2, 2}));
  EXPECT_EQ(can.meter().duplicated, 2u);
  EXPECT_EQ(can.meter().frames, 4u);
}

TEST_F(FaultyCanTest, RandomLossHasItsProbabilityAndIsCounted) {
  // 20000 frames at p = 0.25: 5000 lost expected, sigma sqrt(20000 0.25 0.75) = 61; within 4 sigma.
  spec.loss_probability = 0.25;
  FaultyCan can(inner, clock, spec, 11);
  for (int n = 0; n < 20000; ++n) {
    ASSERT_EQ(can.Send(Numbered(static_cast<std::uint8_t>(n))), hal::Status::kOk);
    Delivered(inner);  // keep the fake's fixed queue from filling
  }
  EXPECT_NEAR(static_cast<double>(can.meter().dropped), 5000.0, 4 * 61.0);
  EXPECT_EQ(can.meter().dropped + can.meter().frames, 20000u);
}

TEST(FaultyCan, OneFaultDoesNotShiftAnothersDraws) {
  // The same seed with and without a burst: outside the burst the same frames are lost, because every
  // frame draws its random numbers whatever happens to it.
  const auto run = [](bool with_burst) {
    hal::testing::FakeCan inner;
    hal::testing::ManualClock clock;
    BusFaultSpec spec;
    spec.loss_probability = 0.3;
    if (with_burst) {
      spec.burst_from_ns = 20;
      spec.burst_length_ns = 20;
    }
    FaultyCan can(inner, clock, spec, 5);
    for (std::uint8_t n = 0; n < 60; ++n) {
      clock.SetNowNs(n);
      EXPECT_EQ(can.Send(Numbered(n)), hal::Status::kOk);
    }
    return Delivered(inner);
  };
  std::vector<int> expected;
  for (int n : run(false)) {
    if (n < 20 || n >= 40) expected.push_back(n);
  }
  EXPECT_EQ(run(true), expected);
}

TEST_F(FaultyCanTest, AFrameTheInnerBusRefusesIsNotMetered) {
  inner.SetSendResult(hal::Status::kResourceExhausted);
  FaultyCan can(inner, clock, spec, 1);
  EXPECT_EQ(can.Send(Numbered(1)), hal::Status::kOk);  // put on a wire that was not there: as if lost
  EXPECT_EQ(can.meter().frames, 0u);
  EXPECT_EQ(can.meter().nominal_bits, 0u);
}

}  // namespace
}  // namespace cdpr::sim
