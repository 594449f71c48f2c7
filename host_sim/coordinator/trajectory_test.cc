#include "coordinator/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cdpr::coordinator {
namespace {

constexpr ProfileLimits kLimits{0.5, 0.25, 0.4};

TEST(SmoothedTrapezoid, DurationOfALongMoveIsCruisePlusRampPlusSmoothing) {
  // 4 m at 0.5 m/s with 0.25 m/s^2: t_a = 2 s, cruise = 4 / 0.5 - 2 = 6 s, T = 2 t_a + t_c + tau = 10.4 s.
  const SmoothedTrapezoid p(4.0, kLimits);
  EXPECT_NEAR(p.duration_s(), 10.4, 1e-12);
  EXPECT_NEAR(p.Position(p.duration_s()), 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.Position(0.0), 0.0);
}

TEST(SmoothedTrapezoid, ShortMoveIsATriangleBelowTheVelocityLimit) {
  // 0.25 m: t_a = sqrt(0.25 / 0.25) = 1 s, peak 0.25 m/s, T = 2 + tau.
  const SmoothedTrapezoid p(0.25, kLimits);
  EXPECT_NEAR(p.duration_s(), 2.4, 1e-12);
  double vmax = 0;
  for (int i = 0; i * 1e-3 <= p.duration_s(); ++i) vmax = std::fmax(vmax, p.Velocity(i * 1e-3));
  EXPECT_LT(vmax, 0.25 + 1e-12);
  EXPECT_GT(vmax, 0.2);
}

TEST(SmoothedTrapezoid, LimitsHoldAndDerivativesMatchFiniteDifferences) {
  const SmoothedTrapezoid p(4.0, kLimits);
  const double h = 1e-4;
  double previous_a = 0;
  for (int i = 0; h + i * 0.01 < p.duration_s() - h; ++i) {
    const double t = h + i * 0.01;
    const double v = p.Velocity(t), a = p.Acceleration(t);
    EXPECT_LE(v, kLimits.velocity_max_m_per_s + 1e-12);
    EXPECT_GE(v, 0.0);
    EXPECT_LE(std::fabs(a), kLimits.acceleration_max_m_per_s2 + 1e-12);
    EXPECT_NEAR((p.Position(t + h) - p.Position(t - h)) / (2 * h), v, 1e-6) << "t = " << t;
    EXPECT_NEAR((p.Velocity(t + h) - p.Velocity(t - h)) / (2 * h), a, 1e-6) << "t = " << t;
    // Continuous acceleration: bounded jerk a_max / tau between samples 10 ms apart.
    EXPECT_LE(std::fabs(a - previous_a), kLimits.acceleration_max_m_per_s2 / kLimits.smoothing_s * 0.01 + 1e-9);
    previous_a = a;
  }
}

TEST(SmoothedTrapezoid, ZeroSmoothingIsThePlainTrapezoid) {
  const SmoothedTrapezoid p(4.0, ProfileLimits{0.5, 0.25, 0.0});
  EXPECT_NEAR(p.duration_s(), 10.0, 1e-12);
  EXPECT_NEAR(p.Position(1.0), 0.5 * 0.25 * 1.0, 1e-12);  // a t^2 / 2
  EXPECT_NEAR(p.Velocity(5.0), 0.5, 1e-12);
}

TEST(Trajectory, VisitsEveryWaypointAndHoldsAtTheEnds) {
  Trajectory traj;
  std::string error;
  const std::vector<Vector3> points{{0, 0, 1}, {2, 0, 1}, {2, 1, 2}};
  ASSERT_TRUE(traj.Build(points, kLimits, 1.0, 0.5, 0.5, &error)) << error;
  EXPECT_EQ(traj.Sample(0.2).position_m, points[0]);
  const double first = SmoothedTrapezoid(2.0, kLimits).duration_s();
  EXPECT_NEAR((traj.Sample(0.5 + first + 0.5).position_m - points[1]).norm(), 0.0, 1e-12);  // during the dwell
  EXPECT_NEAR((traj.Sample(traj.duration_s()).position_m - points[2]).norm(), 0.0, 1e-12);
  const double second = SmoothedTrapezoid(std::sqrt(2.0), kLimits).duration_s();
  EXPECT_NEAR(traj.duration_s(), 0.5 + first + 1.0 + second + 0.5, 1e-12);
}

TEST(Trajectory, RejectsBadInputNamingIt) {
  Trajectory traj;
  std::string error;
  EXPECT_FALSE(traj.Build({}, kLimits, 0, 0, 0, &error));
  EXPECT_NE(error.find("no waypoints"), std::string::npos);
  EXPECT_FALSE(traj.Build({{0, 0, 0}}, ProfileLimits{-1, 1, 0}, 0, 0, 0, &error));
  EXPECT_NE(error.find("velocity_max_m_per_s"), std::string::npos);
  EXPECT_FALSE(traj.Build({{0, 0, NAN}}, kLimits, 0, 0, 0, &error));
  EXPECT_NE(error.find("waypoint 0"), std::string::npos);
}

}  // namespace
}  // namespace cdpr::coordinator
