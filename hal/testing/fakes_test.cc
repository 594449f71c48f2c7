#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hal/testing/fake_cable_sensors.h"
#include "hal/testing/fake_drum.h"
#include "hal/testing/fake_parameter_storage.h"
#include "hal/testing/fake_watchdog.h"
#include "hal/testing/manual_clock.h"

namespace cdpr::hal::testing {
namespace {

TEST(FakeDrumActuator, RefusesCommandsWhileBrakedOrDisabled) {
  FakeDrumActuator drum(10.0f, 5.0f);
  EXPECT_TRUE(drum.GetStatus().brake_engaged);
  EXPECT_EQ(drum.CommandVelocity(1.0f), Status::kFailedPrecondition);
  ASSERT_EQ(drum.Enable(true), Status::kOk);
  EXPECT_EQ(drum.CommandVelocity(1.0f), Status::kFailedPrecondition);  // still braked
  ASSERT_EQ(drum.SetBrake(false), Status::kOk);
  EXPECT_EQ(drum.CommandVelocity(1.0f), Status::kOk);
  EXPECT_EQ(drum.last_velocity_rad_per_s(), 1.0f);
}

TEST(FakeDrumActuator, ClampsToTheLimitAndRejectsNonFinite) {
  FakeDrumActuator drum(10.0f, 5.0f);
  ASSERT_EQ(drum.Enable(true), Status::kOk);
  ASSERT_EQ(drum.SetBrake(false), Status::kOk);
  EXPECT_EQ(drum.CommandTorque(-25.0f), Status::kOutOfRange);
  EXPECT_EQ(drum.last_torque_nm(), -10.0f);
  EXPECT_EQ(drum.CommandTorque(std::numeric_limits<float>::quiet_NaN()), Status::kInvalidArgument);
  EXPECT_EQ(drum.CommandVelocity(std::numeric_limits<float>::infinity()), Status::kInvalidArgument);
  EXPECT_EQ(drum.last_torque_nm(), -10.0f);  // the rejected command changed nothing
  drum.SetDriveFault(true);
  EXPECT_EQ(drum.CommandTorque(1.0f), Status::kFailedPrecondition);
}

TEST(FakeDrumActuator, CommandAtTheLimitIsNotClampedAndAFaultedDriveStaysOff) {
  FakeDrumActuator drum(10.0f, 5.0f);
  ASSERT_EQ(drum.Enable(true), Status::kOk);
  ASSERT_EQ(drum.SetBrake(false), Status::kOk);
  EXPECT_EQ(drum.CommandVelocity(5.0f), Status::kOk);
  EXPECT_EQ(drum.CommandVelocity(-5.0f), Status::kOk);
  EXPECT_EQ(drum.CommandVelocity(std::nextafter(5.0f, 6.0f)), Status::kOutOfRange);
  EXPECT_EQ(drum.last_velocity_rad_per_s(), 5.0f);
  EXPECT_EQ(drum.CommandTorque(10.0f), Status::kOk);
  ASSERT_EQ(drum.Enable(false), Status::kOk);
  drum.SetDriveFault(true);
  EXPECT_EQ(drum.Enable(true), Status::kFailedPrecondition);
  EXPECT_FALSE(drum.GetStatus().enabled);
}

TEST(FakeDrumEncoder, ReportsFaults) {
  FakeDrumEncoder encoder;
  encoder.Set(-123456789012, 7);
  EncoderReading r;
  ASSERT_EQ(encoder.Read(r), Status::kOk);
  EXPECT_EQ(r.counts, -123456789012);
  encoder.SetResult(Status::kDataLoss);
  EXPECT_EQ(encoder.Read(r), Status::kDataLoss);
}

TEST(FakeSensors, NoSampleBeforeTheFirstOneAndNaNPassesThrough) {
  FakeTensionSensor tension;
  TensionReading t;
  EXPECT_EQ(tension.Read(t), Status::kUnavailable);
  tension.Set(std::numeric_limits<float>::quiet_NaN());
  ASSERT_EQ(tension.Read(t), Status::kOk);  // a broken gauge is the controller's to detect
  EXPECT_NE(t.tension_n, t.tension_n);
  FakeSlopeSensor slope;
  slope.Set(-0.25f, 10);
  SlopeReading s;
  ASSERT_EQ(slope.Read(s), Status::kOk);
  EXPECT_EQ(s.slope_rad, -0.25f);
  slope.SetResult(Status::kDataLoss);
  EXPECT_EQ(slope.Read(s), Status::kDataLoss);
}

TEST(FakeWatchdog, ExpiresWhenNotFedInTime) {
  ManualClock clock;
  FakeWatchdog dog(clock);
  EXPECT_EQ(dog.Feed(), Status::kFailedPrecondition);
  EXPECT_EQ(dog.Start(0), Status::kInvalidArgument);
  ASSERT_EQ(dog.Start(10), Status::kOk);
  clock.AdvanceNs(9000000);
  EXPECT_FALSE(dog.Expired());
  ASSERT_EQ(dog.Feed(), Status::kOk);
  clock.AdvanceNs(10000000);
  EXPECT_FALSE(dog.Expired());  // exactly the timeout since the last feed
  clock.AdvanceNs(1);
  EXPECT_TRUE(dog.Expired());
}

TEST(FakeParameterStorage, OnlyCommittedValuesSurviveAPowerCycle) {
  FakeParameterStorage<2> storage;
  float v = 0.0f;
  EXPECT_EQ(storage.Read(1, v), Status::kNotFound);
  ASSERT_EQ(storage.Write(1, 0.0675f), Status::kOk);
  ASSERT_EQ(storage.Commit(), Status::kOk);
  ASSERT_EQ(storage.Write(2, 5.0f), Status::kOk);
  EXPECT_EQ(storage.Write(3, 5.0f), Status::kResourceExhausted);
  EXPECT_EQ(storage.Write(1, std::numeric_limits<float>::infinity()), Status::kInvalidArgument);
  storage.PowerCycle();
  ASSERT_EQ(storage.Read(1, v), Status::kOk);
  EXPECT_EQ(v, 0.0675f);
  EXPECT_EQ(storage.Read(2, v), Status::kNotFound);
  storage.SetCommitResult(Status::kInternal);
  EXPECT_EQ(storage.Commit(), Status::kInternal);
}

}  // namespace
}  // namespace cdpr::hal::testing
