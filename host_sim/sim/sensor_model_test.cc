// One sensor channel: gain error, offset, delay, drift and a stuck converter, each against values worked out by
// hand from its definition in sensor_model.h; the noise against its stated RMS.
#include "sim/sensor_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cdpr::sim {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(SensorChannel, AReadingIsTheGainTimesTheTrueValuePlusTheOffset) {
  SensorSpec spec;
  spec.offset = 5;
  spec.gain_error = 0.01;
  SensorChannel c(spec, 1);
  ASSERT_TRUE(c.Update(1000, 0));
  // 1.01 x 1000 + 5, in double: a few ulps of 1015.
  EXPECT_NEAR(c.value(), 1015.0, 1e-12 * 1015.0);
}

TEST(SensorChannel, ADelayReadsTheTrueValueThatFarBackBetweenTheLastTwoUpdates) {
  SensorSpec spec;
  spec.delay_ns = kMs / 4;
  SensorChannel c(spec, 1);
  // The true value is a ramp of 1 per ms, updated every ms: the sample at k ms reads k - 0.25.
  ASSERT_TRUE(c.Update(0, 0));
  EXPECT_EQ(c.value(), 0.0);  // no history yet: the value now
  for (int k = 1; k <= 5; ++k) {
    ASSERT_TRUE(c.Update(k, k * kMs));
    EXPECT_NEAR(c.value(), k - 0.25, 1e-12) << k;
  }
}

TEST(SensorChannel, ADelayOfOneUpdatePeriodReadsThePreviousTrueValueAndNoFurther) {
  SensorSpec spec;
  spec.delay_ns = kMs;
  SensorChannel one(spec, 1);
  spec.delay_ns = 3 * kMs;  // beyond the two values the model keeps: clamped to the previous one
  SensorChannel three(spec, 1);
  for (int k = 0; k <= 3; ++k) {
    ASSERT_TRUE(one.Update(10.0 * k, k * kMs));
    ASSERT_TRUE(three.Update(10.0 * k, k * kMs));
  }
  EXPECT_EQ(one.value(), 20.0);
  EXPECT_EQ(three.value(), 20.0);
}

TEST(SensorChannel, ADriftingSensorAddsItsRateTimesTheTimeSinceItStarted) {
  SensorChannel c(SensorSpec{}, 1);
  c.SetFailure({SensorFailure::kDrifting, 1000 * kMs, 0, 10.0});
  ASSERT_TRUE(c.Update(100, 999 * kMs));
  EXPECT_EQ(c.value(), 100.0);  // before: no drift
  ASSERT_TRUE(c.Update(100, 1000 * kMs));
  EXPECT_EQ(c.value(), 100.0);  // at the start: none yet
  ASSERT_TRUE(c.Update(100, 1500 * kMs));
  EXPECT_NEAR(c.value(), 105.0, 1e-12);  // 10 N/s for 0.5 s
}

TEST(SensorChannel, AStuckSensorKeepsItsLastSampleAndItsTimestamp) {
  SensorChannel c(SensorSpec{}, 1);
  c.SetFailure({SensorFailure::kStuck, 2 * kMs, 0, 0});
  ASSERT_TRUE(c.Update(7, kMs));
  ASSERT_TRUE(c.Update(8, 2 * kMs));
  ASSERT_TRUE(c.Update(9, 3 * kMs));
  EXPECT_EQ(c.value(), 7.0);
  EXPECT_EQ(c.sample_time_ns(), kMs);
}

TEST(SensorChannel, TheNoiseHasTheStatedRms) {
  SensorSpec spec;
  spec.noise_stddev = 10;
  SensorChannel c(spec, 42);
  const int n = 20000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(c.Update(0, k * kMs));
    sum += c.value();
    sum2 += c.value() * c.value();
  }
  const double mean = sum / n, rms = std::sqrt(sum2 / n - mean * mean);
  // The sample RMS of n normal values has a relative standard error of 1 / sqrt(2 n) = 0.5 %: 3 % is 6 of them;
  // the mean's standard error is 10 / sqrt(n) = 0.07: 0.5 is 7 of them.
  EXPECT_NEAR(rms, 10.0, 0.3);
  EXPECT_NEAR(mean, 0.0, 0.5);
}

}  // namespace
}  // namespace cdpr::sim
