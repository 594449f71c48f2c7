#include <gtest/gtest.h>

#include "winch/setpoint.h"

namespace cdpr::winch {
namespace {

constexpr std::int64_t kMs = 1'000'000;

float LengthAt(const SetpointInterpolator& s, std::int64_t t_ns) {
  CableSetpoint out;
  bool stale = false;
  EXPECT_TRUE(s.Sample(t_ns, out, stale));
  return out.unstrained_length_m;
}

TEST(SetpointInterpolatorTest, NothingBeforeTheFirstSetpoint) {
  SetpointInterpolator s;
  CableSetpoint out;
  bool stale = false;
  EXPECT_FALSE(s.Sample(0, out, stale));
}

TEST(SetpointInterpolatorTest, FirstSetpointIsHeldNotRampedTo) {
  SetpointInterpolator s;
  s.Push({5.0f, 100.0f}, 8 * kMs, 0);
  EXPECT_EQ(LengthAt(s, 0), 5.0f);
  EXPECT_EQ(LengthAt(s, 4 * kMs), 5.0f);
}

TEST(SetpointInterpolatorTest, InterpolatesBetweenInstantsTheSetpointsAreFor) {
  SetpointInterpolator s;
  // Exchange every 4 ms, each setpoint for 8 ms after its Sync: values 1, 2, 3 for 8, 12, 16 ms.
  s.Push({1.0f, 10.0f}, 8 * kMs, 0);
  s.Push({2.0f, 20.0f}, 12 * kMs, 4 * kMs);
  EXPECT_FLOAT_EQ(LengthAt(s, 8 * kMs), 1.0f);
  EXPECT_FLOAT_EQ(LengthAt(s, 9 * kMs), 1.25f);
  s.Push({3.0f, 30.0f}, 16 * kMs, 8 * kMs);
  EXPECT_FLOAT_EQ(LengthAt(s, 10 * kMs), 1.5f);
  EXPECT_FLOAT_EQ(LengthAt(s, 12 * kMs), 2.0f);
  EXPECT_FLOAT_EQ(LengthAt(s, 14 * kMs), 2.5f);
  CableSetpoint out;
  bool stale = true;
  s.Sample(15 * kMs, out, stale);
  EXPECT_FALSE(stale);
  EXPECT_FLOAT_EQ(out.planned_horizontal_force_n, 27.5f);
}

TEST(SetpointInterpolatorTest, HoldsAndFlagsStalePastTheNewest) {
  SetpointInterpolator s;
  s.Push({1.0f, 10.0f}, 8 * kMs, 0);
  s.Push({2.0f, 20.0f}, 12 * kMs, 4 * kMs);
  CableSetpoint out;
  bool stale = false;
  s.Sample(20 * kMs, out, stale);
  EXPECT_TRUE(stale);
  EXPECT_EQ(out.unstrained_length_m, 2.0f);
}

TEST(SetpointInterpolatorTest, LateSetpointStartsFromTheHeldValue) {
  SetpointInterpolator s;
  s.Push({1.0f, 10.0f}, 8 * kMs, 0);
  s.Push({2.0f, 20.0f}, 12 * kMs, 4 * kMs);
  // Frames lost: the next one comes at 20 ms for 24 ms. No jump at 20 ms, then a ramp to 24 ms.
  s.Push({4.0f, 40.0f}, 24 * kMs, 20 * kMs);
  EXPECT_FLOAT_EQ(LengthAt(s, 20 * kMs), 2.0f);
  EXPECT_FLOAT_EQ(LengthAt(s, 22 * kMs), 3.0f);
  EXPECT_FLOAT_EQ(LengthAt(s, 24 * kMs), 4.0f);
}

TEST(SetpointInterpolatorTest, IsContinuousAtEveryArrival) {
  SetpointInterpolator s;
  float last = 0.0f;
  for (int k = 0; k < 50; ++k) {
    const std::int64_t now = std::int64_t{k} * 4 * kMs;
    const float before = k == 0 ? 0.0f : LengthAt(s, now);
    s.Push({static_cast<float>(k * k), 1.0f}, now + 8 * kMs, now);
    if (k > 0) {
      EXPECT_EQ(LengthAt(s, now), before) << "k = " << k;
      EXPECT_GE(LengthAt(s, now), last);
      last = LengthAt(s, now);
    }
  }
}

}  // namespace
}  // namespace cdpr::winch
