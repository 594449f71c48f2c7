// SensorFrontEnd alone on the HAL's sensor fakes: each reading's range at both edges, the fault each broken
// reading is named by (the first of a cycle), staleness at the timeout's edge, and the forward model against
// the __float128 elastic catenary of cable_oracle_test.h.
#include "winch/sensor_front_end.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "cable_oracle_test.h"
#include "hal/testing/fake_cable_sensors.h"
#include "hal/testing/fake_drum.h"
#include "winch/config.h"
#include "winch/cycle_record.h"

namespace cdpr::winch {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kTimeoutNs = 5 * kMs;

class SensorFrontEndTest : public ::testing::Test {
 protected:
  SensorFrontEndTest() {
    config_.length_at_zero_count_m = 2.0f;
    front_end_.Configure(config_, kTimeoutNs);
    encoder_.Set(0);
    tension_.Set(1000.0f);
    slope_.Set(-0.3f);
  }
  SensorFault Read(std::int64_t now_ns, bool relied_on = false, bool tension_lost = false) {
    return front_end_.Read(CableSensors{encoder_, tension_, slope_}, now_ns, relied_on, tension_lost, config_, record_);
  }
  void ExpectFault(const SensorFault& fault, FaultCode code) {
    EXPECT_EQ(fault.code, code) << protocol::Name(fault.code);
    EXPECT_FALSE(record_.measurements_valid);
  }

  WinchConfig config_;
  hal::testing::FakeDrumEncoder encoder_;
  hal::testing::FakeTensionSensor tension_;
  hal::testing::FakeSlopeSensor slope_;
  SensorFrontEnd front_end_;
  CycleRecord record_;
};

TEST_F(SensorFrontEndTest, EncoderCountsBecomeTheUnstrainedLength) {
  encoder_.Set(32768);  // half a turn of the 65536-count encoder
  ASSERT_EQ(Read(kMs).code, FaultCode::kNone);
  EXPECT_TRUE(record_.measurements_valid);
  // 2 m + pi * 0.0675 m, by hand; tolerance: a few float ulps at 2.2 m (2.4e-7 m each).
  EXPECT_NEAR(record_.measured_length_m, 2.0 + 3.141592653589793 * 0.0675, 1e-6);
  encoder_.Set(-65536);  // one turn in: 2 m - 2 pi 0.0675 m
  ASSERT_EQ(Read(2 * kMs).code, FaultCode::kNone);
  EXPECT_NEAR(record_.measured_length_m, 2.0 - 6.283185307179586 * 0.0675, 1e-6);
}

TEST_F(SensorFrontEndTest, AnEncoderThatFailsIsAnEncoderFault) {
  encoder_.SetResult(hal::Status::kDataLoss);
  const SensorFault fault = Read(kMs);
  ExpectFault(fault, FaultCode::kEncoderFault);
  EXPECT_TRUE(std::isnan(fault.detail));
}

TEST_F(SensorFrontEndTest, TensionIsTakenAtBothEdgesOfTheSensorRange) {
  tension_.Set(0.0f);
  ASSERT_EQ(Read(kMs).code, FaultCode::kNone);
  EXPECT_EQ(record_.tension_n, 0.0f);
  tension_.Set(config_.tension_sensor_max_n);
  ASSERT_EQ(Read(2 * kMs).code, FaultCode::kNone);
  EXPECT_EQ(record_.tension_n, config_.tension_sensor_max_n);
  EXPECT_TRUE(record_.measurements_valid);
}

// The gauges' calibration takes each reading back to what the cable has: T = (reading - offset) / (1 + gain
// error), slope = reading - offset; the sensor's range stays on the reading itself (the largest reading is
// taken, one float above it refused, whatever the calibration makes of it); a reading kept while no new one
// arrives is calibrated alike.
TEST_F(SensorFrontEndTest, TheGaugesCalibrationGivesTheCablesTensionAndSlope) {
  config_.tension_offset_n = 25.0f;
  config_.tension_gain_error = 0.01f;
  config_.slope_offset_rad = 0.002f;
  front_end_.Configure(config_, kTimeoutNs);
  tension_.Set(1035.0f);  // a 1000 N cable on a gauge 1 % high and 25 N off
  slope_.Set(-0.298f);
  ASSERT_EQ(Read(kMs).code, FaultCode::kNone);
  // By hand: (1035 - 25) / 1.01 = 1000 N; float rounding of the three steps, a few ulps of 1000 N (6e-5 each).
  EXPECT_NEAR(record_.tension_n, 1000.0f, 3e-4f);
  EXPECT_NEAR(record_.slope_rad, -0.3f, 1e-7f);
  tension_.SetResult(hal::Status::kUnavailable);  // nothing new: the kept reading, calibrated
  ASSERT_EQ(Read(2 * kMs).code, FaultCode::kNone);
  EXPECT_NEAR(record_.tension_n, 1000.0f, 3e-4f);
  tension_.SetResult(hal::Status::kOk);
  tension_.Set(config_.tension_sensor_max_n);
  ASSERT_EQ(Read(3 * kMs).code, FaultCode::kNone);
  EXPECT_NEAR(record_.tension_n, (10000.0 - 25.0) / 1.01, 3e-3);
  tension_.Set(std::nextafter(config_.tension_sensor_max_n, 2.0f * config_.tension_sensor_max_n));
  ExpectFault(Read(4 * kMs), FaultCode::kTensionOutOfRange);
}

TEST_F(SensorFrontEndTest, TensionOneFloatOutsideTheSensorRangeIsRefusedNamingTheValue) {
  const float above = std::nextafter(config_.tension_sensor_max_n, 2.0f * config_.tension_sensor_max_n);
  tension_.Set(above);
  SensorFault fault = Read(kMs);
  ExpectFault(fault, FaultCode::kTensionOutOfRange);
  EXPECT_EQ(fault.detail, above);
  const float below = -std::numeric_limits<float>::denorm_min();
  tension_.Set(below);
  fault = Read(2 * kMs);
  ExpectFault(fault, FaultCode::kTensionOutOfRange);
  EXPECT_EQ(fault.detail, below);
}

TEST_F(SensorFrontEndTest, NonFiniteOrFailingTensionIsNamed) {
  tension_.Set(std::numeric_limits<float>::infinity());
  ExpectFault(Read(kMs), FaultCode::kTensionNotFinite);
  tension_.SetResult(hal::Status::kDataLoss);
  ExpectFault(Read(2 * kMs), FaultCode::kTensionSensorFault);
}

TEST_F(SensorFrontEndTest, SlopeIsTakenAtBothEdgesAndRefusedOneFloatOutside) {
  slope_.Set(config_.slope_min_rad);
  ASSERT_EQ(Read(kMs).code, FaultCode::kNone);
  EXPECT_EQ(record_.slope_rad, config_.slope_min_rad);
  slope_.Set(config_.slope_max_rad);
  ASSERT_EQ(Read(2 * kMs).code, FaultCode::kNone);
  EXPECT_EQ(record_.slope_rad, config_.slope_max_rad);
  const float above = std::nextafter(config_.slope_max_rad, 2.0f);
  slope_.Set(above);
  const SensorFault fault = Read(3 * kMs);
  ExpectFault(fault, FaultCode::kSlopeOutOfRange);
  EXPECT_EQ(fault.detail, above);
  slope_.Set(std::nextafter(config_.slope_min_rad, -2.0f));
  ExpectFault(Read(4 * kMs), FaultCode::kSlopeOutOfRange);
  slope_.Set(std::numeric_limits<float>::quiet_NaN());
  ExpectFault(Read(5 * kMs), FaultCode::kSlopeNotFinite);
  // Below the range and not finite: named not finite, as a NaN.
  slope_.Set(-std::numeric_limits<float>::infinity());
  ExpectFault(Read(6 * kMs), FaultCode::kSlopeNotFinite);
  slope_.SetResult(hal::Status::kDataLoss);
  ExpectFault(Read(7 * kMs), FaultCode::kSlopeSensorFault);
}

TEST_F(SensorFrontEndTest, TheFirstFaultOfACycleIsTheOneReported) {
  encoder_.SetResult(hal::Status::kDataLoss);
  tension_.Set(std::numeric_limits<float>::quiet_NaN());
  slope_.SetResult(hal::Status::kDataLoss);
  ExpectFault(Read(kMs), FaultCode::kEncoderFault);
  encoder_.SetResult(hal::Status::kOk);
  ExpectFault(Read(2 * kMs), FaultCode::kTensionNotFinite);
}

TEST_F(SensorFrontEndTest, NoSampleYetIsInvalidWithoutAFault) {
  hal::testing::FakeTensionSensor silent;
  SensorFrontEnd front_end;
  front_end.Configure(config_, kTimeoutNs);
  const SensorFault fault = front_end.Read(CableSensors{encoder_, silent, slope_}, kMs, /*relied_on=*/false,
                                           /*tension_lost=*/false, config_, record_);
  EXPECT_EQ(fault.code, FaultCode::kNone);
  EXPECT_FALSE(record_.measurements_valid);
}

TEST_F(SensorFrontEndTest, ASensorWithNothingNewGoesStaleOnlyPastItsTimeoutWhileReliedOn) {
  ASSERT_EQ(Read(kMs, true).code, FaultCode::kNone);  // the last fresh samples, at 1 ms
  tension_.SetResult(hal::Status::kUnavailable);
  // Exactly the timeout old: the previous sample still counts.
  ASSERT_EQ(Read(kMs + kTimeoutNs, true).code, FaultCode::kNone);
  EXPECT_TRUE(record_.measurements_valid);
  // Not relied on (stopped): never stale.
  EXPECT_EQ(Read(kMs + kTimeoutNs + 1, false).code, FaultCode::kNone);
  const SensorFault fault = Read(kMs + kTimeoutNs + 1, true);
  ExpectFault(fault, FaultCode::kTensionSensorStale);
  EXPECT_FLOAT_EQ(fault.detail, 5.000001e-3f);  // the age in s: 5 ms + 1 ns
}

TEST_F(SensorFrontEndTest, ALostGaugesSilenceIsInvalidWithoutAFaultAndTheSlopesIsStillNamed) {
  ASSERT_EQ(Read(kMs, true).code, FaultCode::kNone);
  tension_.SetResult(hal::Status::kUnavailable);
  EXPECT_EQ(Read(kMs + kTimeoutNs + 1, true, true).code, FaultCode::kNone);
  EXPECT_FALSE(record_.measurements_valid);
  slope_.SetResult(hal::Status::kUnavailable);  // its last sample at kMs + kTimeoutNs + 1
  ExpectFault(Read(kMs + 2 * kTimeoutNs + 2, true, true), FaultCode::kSlopeSensorStale);
}

// A lost gauge's readings that are no number and its driver's errors are no faults and never valid; a finite
// reading out of its range is still the fault, one in it is used; the slope's fault of the same cycle is named.
TEST_F(SensorFrontEndTest, ALostGaugesNaNAndErrorsAreNoFaultsItsFiniteReadingsAreCheckedAsEver) {
  for (const float reading_n : {NAN, INFINITY, -INFINITY}) {
    tension_.Set(reading_n);
    EXPECT_EQ(Read(kMs, true, true).code, FaultCode::kNone) << reading_n;
    EXPECT_FALSE(record_.measurements_valid) << reading_n;
  }
  tension_.SetResult(hal::Status::kInternal);
  EXPECT_EQ(Read(kMs, true, true).code, FaultCode::kNone);
  EXPECT_FALSE(record_.measurements_valid);
  tension_.SetResult(hal::Status::kOk);
  tension_.Set(-0.01f);
  ExpectFault(Read(kMs, true, true), FaultCode::kTensionOutOfRange);
  tension_.Set(1000.0f);
  EXPECT_EQ(Read(kMs, true, true).code, FaultCode::kNone);
  EXPECT_TRUE(record_.measurements_valid);
  tension_.Set(NAN);
  slope_.Set(config_.slope_max_rad + 0.1f);
  ExpectFault(Read(kMs, true, true), FaultCode::kSlopeOutOfRange);
}

TEST_F(SensorFrontEndTest, ASlopeSensorWithNothingNewGoesStaleToo) {
  ASSERT_EQ(Read(kMs, true).code, FaultCode::kNone);
  slope_.SetResult(hal::Status::kUnavailable);
  ASSERT_EQ(Read(kMs + kTimeoutNs, true).code, FaultCode::kNone);
  ExpectFault(Read(kMs + kTimeoutNs + 1, true), FaultCode::kSlopeSensorStale);
}

TEST_F(SensorFrontEndTest, TheForwardModelFindsTheCatenarysEnd) {
  constexpr std::int64_t kCounts = std::int64_t{20} * 65536;  // 20 turns: 2 m + 40 pi 0.0675 m, 10.5 m
  encoder_.Set(kCounts);
  ASSERT_EQ(Read(kMs).code, FaultCode::kNone);
  const cable::CableProperties<float> cable{config_.weight_per_length_n_per_m, config_.axial_stiffness_n};
  SensorFrontEnd::EstimateCable(cable, record_);
  ASSERT_TRUE(record_.estimate_valid);
  const testing::ExactCable exact =
      testing::ExactCableEnd(1000, testing::Quad(-0.3f), testing::EncoderLength(kCounts, config_), config_);
  // Float forward model of a 10.5 m cable: tolerances of a few float ulps of each quantity.
  EXPECT_NEAR(record_.horizontal_force_n, static_cast<double>(exact.horizontal_force_n), 1e-3);
  EXPECT_NEAR(record_.estimated_end.span_m, static_cast<double>(exact.span_m), 5e-6);
  EXPECT_NEAR(record_.estimated_end.height_m, static_cast<double>(exact.height_m), 5e-6);
  const double nu = config_.weight_per_length_n_per_m * static_cast<double>(exact.span_m / exact.horizontal_force_n);
  EXPECT_NEAR(record_.nu, nu, 1e-6 * nu);
  const double t_max =
      static_cast<double>(exact.tension_b_n > exact.tension_a_n ? exact.tension_b_n : exact.tension_a_n);
  EXPECT_NEAR(record_.eta, t_max / config_.axial_stiffness_n, 1e-6 * t_max / config_.axial_stiffness_n);
}

TEST_F(SensorFrontEndTest, InvalidMeasurementsGiveNoEstimateAndAWarning) {
  tension_.Set(std::numeric_limits<float>::quiet_NaN());
  (void)Read(kMs);
  record_.warnings = 0;
  const cable::CableProperties<float> cable{config_.weight_per_length_n_per_m, config_.axial_stiffness_n};
  SensorFrontEnd::EstimateCable(cable, record_);
  EXPECT_FALSE(record_.estimate_valid);
  EXPECT_EQ(record_.warnings, warning::kEstimateInvalid);
}

}  // namespace
}  // namespace cdpr::winch
