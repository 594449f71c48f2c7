#include "winch/length_reference.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cdpr::winch {
namespace {

constexpr float kDt = 1e-3f;
constexpr MotionLimits kLimits{1.0f, 4.0f};

TEST(LengthReferenceTest, FollowsATargetInsideTheLimitsWithoutLag) {
  // x(t) = 5 + 0.1 (1 - cos(pi t)): peak speed 0.31 m/s, peak acceleration 0.99 m/s^2, both inside.
  const auto target_at = [](int i) {
    return 5.0f + 0.1f * (1.0f - std::cos(3.14159265f * static_cast<float>(i) * kDt));
  };
  LengthReference r;
  r.Reset(5.0f);
  for (int i = 1; i <= 2000; ++i) {
    const float target = target_at(i);
    const float velocity = (target - target_at(i - 1)) / kDt;
    EXPECT_FALSE(r.Step(target, velocity, kLimits, kDt)) << i;
    EXPECT_NEAR(r.length_m(), target, 2e-6f) << i;
  }
}

TEST(LengthReferenceTest, StepIsApproachedAtTheLimitsWithoutOvershoot) {
  LengthReference r;
  r.Reset(0.0f);
  float previous_velocity = 0.0f;
  float peak = 0.0f;
  int steps = 0;
  while (std::abs(r.length_m() - 2.0f) > 1e-6f && steps < 10000) {
    r.Step(2.0f, 0.0f, kLimits, kDt);
    EXPECT_LE(std::abs(r.velocity_m_per_s()), 1.0f + 1e-6f);
    EXPECT_LE(std::abs(r.velocity_m_per_s() - previous_velocity), 4.0f * kDt + 1e-6f);
    previous_velocity = r.velocity_m_per_s();
    peak = std::max(peak, r.length_m());
    ++steps;
  }
  EXPECT_LE(peak, 2.0f + 1e-5f);
  // Trapezoid: 0.25 s up, 1.75 s at 1 m/s, 0.25 s down = 2.25 s; discrete braking adds a few cycles.
  EXPECT_GE(steps, 2240);
  EXPECT_LE(steps, 2350);
}

TEST(LengthReferenceTest, ResetStartsAtRest) {
  LengthReference r;
  r.Reset(0.0f);
  for (int i = 0; i < 100; ++i) r.Step(10.0f, 0.0f, kLimits, kDt);
  ASSERT_GT(r.velocity_m_per_s(), 0.3f);
  r.Reset(3.0f);
  EXPECT_EQ(r.length_m(), 3.0f);
  EXPECT_EQ(r.velocity_m_per_s(), 0.0f);
}

TEST(LengthReferenceTest, TargetVelocityAboveTheLimitIsCut) {
  LengthReference r;
  r.Reset(0.0f);
  EXPECT_TRUE(r.Step(0.005f, 5.0f, kLimits, kDt));
  EXPECT_LE(r.velocity_m_per_s(), 4.0f * kDt + 1e-7f);  // and the acceleration limit on top
}

}  // namespace
}  // namespace cdpr::winch
