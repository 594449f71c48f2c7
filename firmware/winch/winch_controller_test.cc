#include "winch/winch_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "cable_oracle_test.h"
#include "winch_bench_test.h"

namespace cdpr::winch {
namespace {

using protocol::ParameterCommand;
using protocol::ParameterKey;
using protocol::StateCommandCode;
using testing::CommandFrame;
using testing::HeartbeatFrame;
using testing::ParameterFrame;
using testing::SetpointFrame;
using testing::SyncFrame;

constexpr std::uint8_t kNode = 3;
const float kPlannedTbx = 1000.0f * std::cos(-0.3f);  // the tbx the bench's sensors imply

class WinchControllerTest : public testing::Bench {
 protected:
  WinchControllerTest() : Bench(kNode) {}
};

// --- States and transitions -------------------------------------------------------------------------

TEST_F(WinchControllerTest, BootsIntoPreOperationalWithDriveOffAndBrakeOn) {
  controller_.emplace(plant_.Hal(), config_);
  EXPECT_EQ(controller_->state(), WinchState::kBoot);
  Cycle();
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_FALSE(plant_.drum.GetStatus().enabled);
  EXPECT_TRUE(plant_.drum.GetStatus().brake_engaged);
  EXPECT_EQ(plant_.can.filter_count(), 5u);
  EXPECT_TRUE(plant_.watchdog.started());
  ASSERT_EQ(sent_.heartbeats, 1);
  EXPECT_EQ(sent_.last_heartbeat.state, WinchState::kPreOperational);
}

TEST_F(WinchControllerTest, FeedsTheWatchdogEveryCycle) {
  Boot();
  Cycles(500);
  EXPECT_FALSE(plant_.watchdog.Expired());
  EXPECT_GE(plant_.watchdog.feed_count(), 500u);
}

TEST_F(WinchControllerTest, StartCommandEntersOperationalWithBrakeReleased) {
  BootToOperational();
  EXPECT_TRUE(plant_.drum.GetStatus().enabled);
  EXPECT_FALSE(plant_.drum.GetStatus().brake_engaged);
}

TEST_F(WinchControllerTest, CommandForAnotherNodeIsIgnored) {
  Boot();
  Inject(HeartbeatFrame(0));
  Command(StateCommandCode::kEnterOperational, kNode + 1);
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
  Command(StateCommandCode::kEnterOperational, kNode);
  EXPECT_EQ(controller_->state(), WinchState::kOperational);
}

TEST_F(WinchControllerTest, StartIsRefusedWithoutACoordinatorHeartbeat) {
  Boot();
  Command(StateCommandCode::kEnterOperational);
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_EQ(controller_->counters().commands_rejected, 1u);
}

TEST_F(WinchControllerTest, StartIsRefusedWithoutSensorSamples) {
  plant_.tension = hal::testing::FakeTensionSensor{};  // never delivered a sample
  Boot();
  Inject(HeartbeatFrame(0));
  Command(StateCommandCode::kEnterOperational);
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_EQ(controller_->counters().commands_rejected, 1u);
}

TEST_F(WinchControllerTest, HoldCommandBrakesWithoutAFault) {
  BootToOperational();
  Command(StateCommandCode::kHold);
  EXPECT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_EQ(controller_->fault(), FaultCode::kNone);
  EXPECT_TRUE(plant_.drum.GetStatus().brake_engaged);
  EXPECT_TRUE(plant_.drum.GetStatus().enabled);
  EXPECT_EQ(sent_.fault_reports, 0);
}

TEST_F(WinchControllerTest, HoldResumesOperationOnStart) {
  BootToOperational();
  Command(StateCommandCode::kHold);
  Command(StateCommandCode::kEnterOperational);
  EXPECT_EQ(controller_->state(), WinchState::kOperational);
  EXPECT_FALSE(plant_.drum.GetStatus().brake_engaged);
}

TEST_F(WinchControllerTest, OperationalAndHoldReturnToPreOperational) {
  BootToOperational();
  Command(StateCommandCode::kEnterPreOperational);
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_FALSE(plant_.drum.GetStatus().enabled);
  Command(StateCommandCode::kEnterOperational);
  Command(StateCommandCode::kHold);
  Command(StateCommandCode::kEnterPreOperational);
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
}

TEST_F(WinchControllerTest, FaultIsLeftOnlyByResetIntoPreOperational) {
  Boot();
  plant_.tension.Set(std::nanf(""));
  Cycle();
  ASSERT_EQ(controller_->state(), WinchState::kFault);
  plant_.tension.Set(kTension);
  Command(StateCommandCode::kEnterOperational);
  Command(StateCommandCode::kEnterPreOperational);
  Command(StateCommandCode::kHold);
  EXPECT_EQ(controller_->state(), WinchState::kFault);
  EXPECT_EQ(controller_->counters().commands_rejected, 3u);
  Command(StateCommandCode::kResetFault);
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_EQ(controller_->fault(), FaultCode::kNone);
  EXPECT_EQ(sent_.last_fault_report.fault_code, FaultCode::kTensionNotFinite);
  EXPECT_FALSE(sent_.last_fault_report.active);  // the report that clears it
}

TEST_F(WinchControllerTest, ResetFaultOutsideFaultIsRejected) {
  BootToOperational();
  Command(StateCommandCode::kResetFault);
  EXPECT_EQ(controller_->state(), WinchState::kOperational);
  EXPECT_EQ(controller_->counters().commands_rejected, 1u);
}

TEST_F(WinchControllerTest, ResetNodeRebootsAndReloadsStoredParameters) {
  Boot();
  ASSERT_EQ(plant_.storage.Write(static_cast<std::uint16_t>(ParameterKey::kTensionMinN), 150.0f), hal::Status::kOk);
  Command(StateCommandCode::kResetNode);
  EXPECT_EQ(controller_->state(), WinchState::kBoot);
  Cycle();
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_EQ(controller_->config().tension_min_n, 150.0f);
}

TEST_F(WinchControllerTest, ResetNodeIsRefusedWhileOperational) {
  BootToOperational();
  Command(StateCommandCode::kResetNode);
  EXPECT_EQ(controller_->state(), WinchState::kOperational);
}

// --- Every fault code ----------------------------------------------------------------------------------

TEST_F(WinchControllerTest, SlackCableHolds) {
  BootToOperational();
  plant_.tension.Set(50.0f);
  Cycle();
  ExpectStoppedFor(WinchState::kHold, FaultCode::kSlackCable);
  EXPECT_EQ(sent_.last_fault_report.detail, 50.0f);
}

TEST_F(WinchControllerTest, OverTensionHolds) {
  BootToOperational();
  plant_.tension.Set(6000.0f);
  Cycle();
  ExpectStoppedFor(WinchState::kHold, FaultCode::kOverTension);
}

TEST_F(WinchControllerTest, SetpointOutsideTheLengthRangeHolds) {
  BootToOperational();
  setpoint_length_m_ = 31.0f;  // length_max_m = 30
  Cycles(4);
  ExpectStoppedFor(WinchState::kHold, FaultCode::kSetpointOutOfRange);
}

TEST_F(WinchControllerTest, BusOffHolds) {
  BootToOperational();
  plant_.can.SetBusState(hal::CanBusState::kBusOff, 255, 0);
  Cycle();
  EXPECT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_EQ(controller_->fault(), FaultCode::kBusOff);
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kBusOff), 1);
  EXPECT_GT(controller_->counters().send_failures, 0u);  // its report could not go out
}

TEST_F(WinchControllerTest, NonFiniteTensionFaults) {
  BootToOperational();
  plant_.tension.Set(std::nanf(""));
  Cycle();
  ExpectStoppedFor(WinchState::kFault, FaultCode::kTensionNotFinite);
}

TEST_F(WinchControllerTest, TensionOutsideTheSensorRangeFaults) {
  BootToOperational();
  plant_.tension.Set(-1.0f);
  Cycle();
  ExpectStoppedFor(WinchState::kFault, FaultCode::kTensionOutOfRange);
}

TEST_F(WinchControllerTest, TensionSensorReportingAFaultFaults) {
  BootToOperational();
  plant_.tension.SetResult(hal::Status::kDataLoss);
  Cycle();
  ExpectStoppedFor(WinchState::kFault, FaultCode::kTensionSensorFault);
}

TEST_F(WinchControllerTest, NonFiniteSlopeFaults) {
  BootToOperational();
  plant_.slope.Set(std::numeric_limits<float>::infinity());
  Cycle();
  ExpectStoppedFor(WinchState::kFault, FaultCode::kSlopeNotFinite);
}

TEST_F(WinchControllerTest, SlopeOutsideItsRangeFaults) {
  BootToOperational();
  plant_.slope.Set(1.55f);  // slope_max_rad = 1.5
  Cycle();
  ExpectStoppedFor(WinchState::kFault, FaultCode::kSlopeOutOfRange);
}

TEST_F(WinchControllerTest, SlopeSensorReportingAFaultFaults) {
  BootToOperational();
  plant_.slope.SetResult(hal::Status::kDataLoss);
  Cycle();
  ExpectStoppedFor(WinchState::kFault, FaultCode::kSlopeSensorFault);
}

TEST_F(WinchControllerTest, EncoderFaultFaults) {
  BootToOperational();
  plant_.encoder.SetResult(hal::Status::kDataLoss);
  Cycle();
  ExpectStoppedFor(WinchState::kFault, FaultCode::kEncoderFault);
}

TEST_F(WinchControllerTest, EncoderLengthOutsideTheRangeFaults) {
  BootToOperational();
  plant_.SetLength(0.05, controller_->config());  // length_min_m = 0.1
  Cycle();
  ExpectStoppedFor(WinchState::kFault, FaultCode::kEncoderFault);
}

TEST_F(WinchControllerTest, DriveFaultFaults) {
  BootToOperational();
  plant_.drum.SetDriveFault(true);
  Cycle();
  ExpectStoppedFor(WinchState::kFault, FaultCode::kDriveFault);
}

TEST_F(WinchControllerTest, MeasurementsTheForwardModelRejectsFault) {
  config_.tension_min_n = 0.0f;  // a zero tension is then not slack, but the forward model needs tbx > 0
  BootToOperational();
  plant_.tension.Set(0.0f);
  Cycle();
  ExpectStoppedFor(WinchState::kFault, FaultCode::kInvalidModelInput);
  EXPECT_EQ(controller_->last_cycle().model_status, cable::Status::kTensionNotPositive);
}

TEST_F(WinchControllerTest, TargetTheCableModelRejectsFaults) {
  BootToOperational();
  setpoint_tbx_n_ = 0.1f;  // nu = w xb / tbx = 0.63 * 9.7 / 0.1 > 50: too slack to evaluate
  Cycles(16);              // the interpolation reaches it 8 ms after the setpoint's Sync
  ExpectStoppedFor(WinchState::kFault, FaultCode::kInvalidModelInput);
  EXPECT_EQ(controller_->last_cycle().model_status, cable::Status::kTooSlack);
}

TEST_F(WinchControllerTest, FollowingErrorFaults) {
  BootToOperational();
  plant_.drum_frozen = true;
  setpoint_length_m_ += 1.0f;
  Cycles(300);
  ExpectStoppedFor(WinchState::kFault, FaultCode::kFollowingError);
  EXPECT_GT(sent_.last_fault_report.detail, 0.05f);
}

TEST_F(WinchControllerTest, InvalidStoredConfigurationFaultsAtBoot) {
  // above tension_max_n
  ASSERT_EQ(plant_.storage.Write(static_cast<std::uint16_t>(ParameterKey::kTensionMinN), 6000.0f), hal::Status::kOk);
  Boot();
  ExpectStoppedFor(WinchState::kFault, FaultCode::kParameterInvalid);
  EXPECT_EQ(sent_.last_fault_report.detail, static_cast<float>(static_cast<int>(ParameterKey::kTensionMinN)));
}

// A typed field cannot hold a stored fraction or out-of-range code: it keeps its default, and the boot
// faults naming the key all the same.
TEST_F(WinchControllerTest, StoredValueATypedFieldCannotHoldFaultsAtBootNamingIt) {
  ASSERT_EQ(plant_.storage.Write(static_cast<std::uint16_t>(ParameterKey::kModelOrder), 2.5f), hal::Status::kOk);
  ASSERT_EQ(plant_.storage.Write(static_cast<std::uint16_t>(ParameterKey::kFeedbackUse), 3.0f), hal::Status::kOk);
  Boot();
  ExpectStoppedFor(WinchState::kFault, FaultCode::kParameterInvalid);
  EXPECT_EQ(sent_.last_fault_report.detail, static_cast<float>(static_cast<int>(ParameterKey::kModelOrder)));
  EXPECT_EQ(controller_->config().model_order, cable::SeriesOrder::kThirdOrder);
  EXPECT_EQ(controller_->config().feedback_use, FeedbackUse::kMeasuredTension);
}

TEST_F(WinchControllerTest, StoredTypedValuesInRangeAreTaken) {
  ASSERT_EQ(plant_.storage.Write(static_cast<std::uint16_t>(ParameterKey::kModelOrder), 2.0f), hal::Status::kOk);
  ASSERT_EQ(plant_.storage.Write(static_cast<std::uint16_t>(ParameterKey::kFeedbackUse), 0.0f), hal::Status::kOk);
  Boot();
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_EQ(controller_->config().model_order, cable::SeriesOrder::kMassAndElastic);
  EXPECT_EQ(controller_->config().feedback_use, FeedbackUse::kPlannedTension);
}

TEST_F(WinchControllerTest, BadConfigurationCanBeRepairedOverTheBusThenReset) {
  ASSERT_EQ(plant_.storage.Write(static_cast<std::uint16_t>(ParameterKey::kTensionMinN), 6000.0f), hal::Status::kOk);
  Boot();
  Command(StateCommandCode::kResetFault);
  EXPECT_EQ(controller_->state(), WinchState::kFault);  // still invalid
  Inject(ParameterFrame(kNode, ParameterCommand::kWrite, ParameterKey::kTensionMinN, 120.0f));
  Cycle();
  EXPECT_EQ(sent_.last_parameter_response.status, protocol::ParameterStatus::kOk);
  Command(StateCommandCode::kResetFault);
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
}

// A written range that the cable's own slope falls outside of faults the winch, and again in the first
// cycle after every reset (sensors are read before frames): the repair has to be possible in fault.
TEST_F(WinchControllerTest, RangeWriteThatExcludesTheReadingsCanBeRepairedInFault) {
  Boot();
  Inject(ParameterFrame(kNode, ParameterCommand::kWrite, ParameterKey::kSlopeMaxRad, -0.5f));  // slope is -0.3
  Cycle();
  ASSERT_EQ(sent_.last_parameter_response.status, protocol::ParameterStatus::kOk);
  Cycle();
  ExpectStoppedFor(WinchState::kFault, FaultCode::kSlopeOutOfRange);
  Command(StateCommandCode::kResetFault);
  Cycle();
  EXPECT_EQ(controller_->state(), WinchState::kFault);  // the cause is still there
  EXPECT_EQ(controller_->fault(), FaultCode::kSlopeOutOfRange);

  Inject(ParameterFrame(kNode, ParameterCommand::kWrite, ParameterKey::kSlopeMaxRad, 1.5f));
  Cycle();
  EXPECT_EQ(sent_.last_parameter_response.status, protocol::ParameterStatus::kOk);
  EXPECT_EQ(controller_->config().slope_max_rad, 1.5f);
  Command(StateCommandCode::kResetFault);
  Cycles(5);
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_EQ(controller_->fault(), FaultCode::kNone);
}

// Writes in fault are range-checked one at a time (a relation may be broken on the way); the reset checks
// the whole, refuses, and says which key.
TEST_F(WinchControllerTest, ResetAfterWritesThatBreakARelationIsRefusedNamingTheKey) {
  Boot();
  plant_.tension.Set(std::nanf(""));
  Cycle();
  ASSERT_EQ(controller_->fault(), FaultCode::kTensionNotFinite);
  plant_.tension.Set(kTension);
  Inject(ParameterFrame(kNode, ParameterCommand::kWrite, ParameterKey::kTensionMinN, 6000.0f));  // max is 5000
  Cycle();
  EXPECT_EQ(sent_.last_parameter_response.status, protocol::ParameterStatus::kOk);
  const std::uint32_t rejected = controller_->counters().commands_rejected;
  Command(StateCommandCode::kResetFault);
  EXPECT_EQ(controller_->state(), WinchState::kFault);
  EXPECT_EQ(controller_->counters().commands_rejected, rejected + 1);
  EXPECT_EQ(controller_->fault(), FaultCode::kParameterInvalid);
  EXPECT_TRUE(sent_.last_fault_report.active);
  EXPECT_EQ(sent_.last_fault_report.fault_code, FaultCode::kParameterInvalid);
  EXPECT_EQ(sent_.last_fault_report.detail, static_cast<float>(static_cast<int>(ParameterKey::kTensionMinN)));
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kParameterInvalid), 1);

  Inject(ParameterFrame(kNode, ParameterCommand::kWrite, ParameterKey::kTensionMinN, 120.0f));
  Cycle();
  Command(StateCommandCode::kResetFault);
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
}

TEST_F(WinchControllerTest, WatchdogResetIsReportedAtBoot) {
  std::destroy_at(&plant_.watchdog);
  new (&plant_.watchdog) hal::testing::FakeWatchdog(plant_.clock, /*last_reset_was_watchdog=*/true);
  Boot();
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_EQ(sent_.last_fault_report.fault_code, FaultCode::kWatchdogReset);
  EXPECT_FALSE(sent_.last_fault_report.active);
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kWatchdogReset), 1);
}

TEST_F(WinchControllerTest, EachStopIsCountedOncePerOccurrence) {
  BootToOperational();
  plant_.tension.Set(50.0f);
  Cycles(10);  // still slack: one hold, one report
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kSlackCable), 1);
  EXPECT_EQ(sent_.fault_reports, 1);
  plant_.tension.Set(kTension);
  Command(StateCommandCode::kEnterOperational);
  plant_.tension.Set(50.0f);
  Cycle();
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kSlackCable), 2);
}

TEST_F(WinchControllerTest, SensorFaultInHoldEscalatesToFault) {
  BootToOperational();
  Command(StateCommandCode::kHold);
  plant_.slope.Set(std::nanf(""));
  Cycle();
  EXPECT_EQ(controller_->state(), WinchState::kFault);
  EXPECT_EQ(controller_->fault(), FaultCode::kSlopeNotFinite);
}

// --- Feedback ------------------------------------------------------------------------------------------

TEST_F(WinchControllerTest, FeedbackAnswersEachSyncWithItsCounter) {
  BootToOperational();
  const int before = sent_.feedback;
  Cycles(40);  // 10 exchange cycles
  EXPECT_EQ(sent_.feedback - before, 10);
  EXPECT_EQ(sent_.last_feedback.sequence, static_cast<std::uint8_t>((sync_counter_ - 1) & 0x0F));
  EXPECT_EQ(sent_.last_feedback.state, WinchState::kOperational);
  EXPECT_NEAR(sent_.last_feedback.unstrained_length_m, plant_.Length(controller_->config()), 2e-5);
  EXPECT_NEAR(sent_.last_feedback.tension_n, kTension, 0.05);
  EXPECT_NEAR(sent_.last_feedback.slope_rad, kSlope, 1e-4);
  EXPECT_FALSE(sent_.last_feedback.fault_active);
  EXPECT_TRUE(sent_.last_feedback.model_valid);
}

TEST_F(WinchControllerTest, ModelValidityWarningIsReportedWhenNuExceedsItsLimit) {
  config_.nu_limit = 0.001f;  // nu here is w xb / tbx = 0.63 * 9.5 / 955 = 0.0063
  BootToOperational();
  Cycles(8);
  EXPECT_TRUE(controller_->last_cycle().warnings & warning::kNuAboveLimit);
  EXPECT_FALSE(controller_->last_cycle().warnings & warning::kEtaAboveLimit);
  EXPECT_FALSE(sent_.last_feedback.model_valid);
  EXPECT_EQ(controller_->state(), WinchState::kOperational);  // a warning, not a stop
  EXPECT_GT(controller_->counters().warning_cycles, 8u);
}

TEST_F(WinchControllerTest, ModelValidityWarningIsReportedWhenEtaExceedsItsLimit) {
  config_.eta_limit = 0.001f;  // eta here is about 1000 / 287178 = 0.0035
  BootToOperational();
  Cycles(8);
  EXPECT_TRUE(controller_->last_cycle().warnings & warning::kEtaAboveLimit);
  EXPECT_FALSE(sent_.last_feedback.model_valid);
}

TEST_F(WinchControllerTest, TracksASetpointRampWithinTenMicrometres) {
  BootToOperational();
  // A ramp at 0.1 m/s, well inside the limits (2 m/s, 5 m/s^2): after the start the drum follows with
  // the two-period lead of the protocol taken out by interpolation.
  const float start = setpoint_length_m_;
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    // The setpoint sent after Sync k is for t_(k+2) = now + 8 ms.
    setpoint_length_m_ = start + 0.1f * static_cast<float>(i + 8) * 1e-3f;
    Cycle();
    if (i > 500) {
      const double expected = start + 0.1 * (i + 1 - 4) * 1e-3;  // the setpoint the interpolation is at
      worst = std::max(worst, std::abs(plant_.Length(controller_->config()) - expected));
    }
  }
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  EXPECT_LT(worst, 4e-4);  // one exchange period of the 0.1 m/s ramp is 4e-4 m: the interpolation's sampling
  EXPECT_NEAR(controller_->last_cycle().reference_velocity_m_per_s, 0.1f, 1e-3f);
}

TEST_F(WinchControllerTest, InterpolatesLinearlyBetweenExchanges) {
  BootToOperational();
  // Setpoints 10.0, 10.004, 10.008, ... (1 m/s at 250 Hz): at 1 kHz the interpolated setpoint must step by
  // 1 mm per control cycle, not 4 mm once per exchange.
  const float base = 10.0f;
  for (int k = 0; k < 12; ++k) {
    setpoint_length_m_ = base + 0.004f * static_cast<float>(k);
    for (int i = 0; i < 4; ++i) Cycle();
  }
  float previous = controller_->last_cycle().setpoint_length_m;
  for (int i = 0; i < 8; ++i) {
    const int exchange = 12 + i / 4;  // a new setpoint every 4 control cycles
    setpoint_length_m_ = base + 0.004f * static_cast<float>(exchange);
    Cycle();
    const float now = controller_->last_cycle().setpoint_length_m;
    EXPECT_NEAR(now - previous, 0.001f, 2e-5f) << "cycle " << i;
    previous = now;
  }
}

TEST_F(WinchControllerTest, ReferenceRespectsSpeedAndAccelerationLimits) {
  config_.velocity_limit_m_per_s = 0.5f;
  config_.acceleration_limit_m_per_s2 = 2.0f;
  config_.following_error_max_m = 1.0f;
  BootToOperational();
  setpoint_length_m_ += 2.0f;  // a 2 m step
  float previous_velocity = controller_->last_cycle().reference_velocity_m_per_s;
  float peak = 0.0f;
  bool limited_seen = false;
  for (int i = 0; i < 6000; ++i) {
    Cycle();
    const CycleRecord& r = controller_->last_cycle();
    EXPECT_LE(std::abs(r.reference_velocity_m_per_s), 0.5f + 1e-6f);
    EXPECT_LE(std::abs(r.reference_velocity_m_per_s - previous_velocity), 2.0f * 1e-3f + 1e-6f);
    limited_seen |= (r.warnings & warning::kMotionLimited) != 0;
    peak = std::max(peak, r.reference_length_m);
    previous_velocity = r.reference_velocity_m_per_s;
  }
  EXPECT_TRUE(limited_seen);
  EXPECT_NEAR(plant_.Length(controller_->config()), setpoint_length_m_, 1e-4);
  EXPECT_LE(peak, setpoint_length_m_ + 1e-4f);  // no overshoot
  // 2 m at 0.5 m/s with 0.25 s ramps each end: about 4.25 s.
}

TEST_F(WinchControllerTest, StartResynchronisesToTheMeasuredLengthWithoutAJump) {
  Boot();
  heartbeats_running_ = true;
  setpoints_running_ = true;
  setpoint_length_m_ = 12.0f;  // 2 m away from the drum
  Inject(HeartbeatFrame(0));
  Cycle();
  Command(StateCommandCode::kEnterOperational);
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  EXPECT_FLOAT_EQ(controller_->last_cycle().reference_length_m,
                  static_cast<float>(plant_.Length(controller_->config())));
  // The first commands grow by at most one acceleration step per cycle.
  float previous = 0.0f;
  for (int i = 0; i < 20; ++i) {
    Cycle();
    const float v = plant_.drum.last_velocity_rad_per_s() * controller_->config().drum_radius_m;
    EXPECT_LE(std::abs(v - previous), 5.0f * 1e-3f * 1.5f) << "cycle " << i;
    previous = v;
  }
}

TEST_F(WinchControllerTest, RestartedControllerResumesWithoutAJumpInTheDrumCommand) {
  BootToOperational();
  for (int i = 0; i < 1000; ++i) {
    setpoint_length_m_ = 10.0f + 0.2f * static_cast<float>(i) * 1e-3f;
    Cycle();
  }
  const double length_at_kill = plant_.Length(controller_->config());
  ASSERT_GT(length_at_kill, 10.1);
  // The process dies: the drive drops its command and brakes; the coordinator holds its setpoints.
  controller_.reset();
  ASSERT_EQ(plant_.drum.SetBrake(true), hal::Status::kOk);
  ASSERT_EQ(plant_.drum.Enable(false), hal::Status::kOk);
  setpoints_running_ = false;
  controller_.emplace(plant_.Hal(), config_);
  Cycle();
  ASSERT_EQ(controller_->state(), WinchState::kPreOperational);
  setpoints_running_ = true;  // the coordinator resumes from where the drum is
  setpoint_length_m_ = static_cast<float>(length_at_kill);
  Command(StateCommandCode::kEnterOperational);
  EXPECT_EQ(controller_->state(), WinchState::kPreOperational) << "no coordinator heartbeat seen yet";
  Inject(HeartbeatFrame(heartbeat_sequence_++ & 0x0F));
  Command(StateCommandCode::kEnterOperational);
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  // Before the kill the drum turned at 0.2 m/s (3 rad/s). After the restart the command starts from rest
  // and changes per cycle by no more than the acceleration limit plus the position loop's answer to
  // an encoder count: (5 m/s^2 * 1 ms + 50 / s * 6.5 um) / 0.0675 m = 0.079 rad/s.
  float previous = 0.0f;
  for (int i = 0; i < 50; ++i) {
    Cycle();
    const float command = plant_.drum.last_velocity_rad_per_s();
    EXPECT_LT(std::abs(command - previous), 0.08f) << "cycle " << i;
    previous = command;
  }
  EXPECT_NEAR(plant_.Length(controller_->config()), length_at_kill, 1e-4);
}

// --- Feedback use: planned, measured, blend -------------------------------------------------------------

// A stiff, nearly weightless horizontal cable: L0 = xb / (1 + tbx / EA) (the elastic bar, (32)), so the
// correction of the target for a measured tbx other than the planned one is known in closed form. The
// estimator passes the measured tension at once (feedback_direct_share 1) unless a test says otherwise.
class FeedbackUseTest : public WinchControllerTest {
 protected:
  void SetUpBar(FeedbackUse use, float direct_share = 1.0f) {
    config_.feedback_direct_share = direct_share;
    config_.weight_per_length_n_per_m = 1e-4f;
    config_.axial_stiffness_n = 1e5f;
    config_.feedback_use = use;
    config_.feedback_blend = 0.25f;
    plant_.slope.Set(0.0f);
    plant_.tension.Set(kTension);
    setpoint_tbx_n_ = 900.0f;
    BootToOperational();
    Cycles(20);
  }
  // xb from the measured L0 and tension: the bar stretched by tbx / EA.
  double Span() const { return 10.0 * (1.0 + 1000.0 / 1e5); }
  double Correction(double used_tbx) const { return Span() / (1 + used_tbx / 1e5) - Span() / (1 + 900.0 / 1e5); }
};

TEST_F(FeedbackUseTest, PlannedTensionUsesTheSetpointUnchanged) {
  SetUpBar(FeedbackUse::kPlannedTension);
  const CycleRecord& r = controller_->last_cycle();
  EXPECT_EQ(r.target_length_m, r.setpoint_length_m);
}

TEST_F(FeedbackUseTest, MeasuredTensionCorrectsForTheStretchItCauses) {
  SetUpBar(FeedbackUse::kMeasuredTension);
  const CycleRecord& r = controller_->last_cycle();
  EXPECT_NEAR(r.target_length_m - r.setpoint_length_m, Correction(1000.0), 2e-5);
  EXPECT_LT(r.target_length_m - r.setpoint_length_m, -0.009f);
}

TEST_F(FeedbackUseTest, BlendWeighsTheMeasuredTension) {
  SetUpBar(FeedbackUse::kBlend);
  const CycleRecord& r = controller_->last_cycle();
  EXPECT_NEAR(r.target_length_m - r.setpoint_length_m, Correction(900.0 + 0.25 * 100.0), 2e-5);
}

TEST_F(FeedbackUseTest, TheEstimatorRampsTheCorrectionInAndRestartsFromThePlan) {
  // The low-pass is updated once per exchange (4 ms): alpha = omega T / (1 + omega T) = 1/2 at omega T = 1
  // (bandwidth 1 / (2 pi 4 ms) = 39.788736 Hz); no direct share. With a constant tension error e the filtered
  // part after k updates is e (1 - 2^-k), so the part of the full correction still missing halves at every
  // update (the bar's L0 is linear in tbx to 1e-3 here).
  config_.feedback_bandwidth_hz = 39.788736f;
  SetUpBar(FeedbackUse::kMeasuredTension, 0.0f);
  const double full = Correction(1000.0);
  Cycles(60);  // 15 more updates: 2^-20 of the correction missing
  EXPECT_NEAR(controller_->last_cycle().target_length_m - controller_->last_cycle().setpoint_length_m, full, 2e-5);
  // Hold and start again: the estimate restarts from the plan (no correction until the first update).
  Command(StateCommandCode::kHold);
  Command(StateCommandCode::kEnterOperational);
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  std::vector<double> missing;
  double last = 0.0;
  for (int i = 0; i < 40 && missing.size() < 4; ++i) {
    if (i > 0) Cycle();  // the start command's own cycle already takes the setpoint sent with it
    const CycleRecord& r = controller_->last_cycle();
    const double correction = double(r.target_length_m) - double(r.setpoint_length_m);
    if (std::abs(correction - last) > 1e-5) missing.push_back(full - correction);
    last = correction;
  }
  ASSERT_EQ(missing.size(), 4u);
  EXPECT_NEAR(missing[0], 0.5 * full, 2e-5);  // e / 2 used after the first update
  for (std::size_t k = 1; k < missing.size(); ++k) EXPECT_NEAR(missing[k], 0.5 * missing[k - 1], 2e-5) << k;
}

// The correction against its definition, L0(tbx_used, B) - L0(tbx_planned, B), from an oracle that shares
// no code with the controller (cable_oracle_test.h): B from Irvine's elastic catenary through the sensors'
// readings and the encoder's length in __float128, L0 from the literal (31) in __float128. The controller
// takes dL0/dtbx where the cable is taut and the tensions close, two evaluations where its error estimate is
// above a micrometre. The estimator passes the measured tbx at once (feedback_direct_share 1), so the tbx
// used is the measured one.
// Planned feedback (feedback_use 0) evaluates (31) at the coordinator's tbx, so the model-validity figures
// it reports are those of the planned cable, not of the measured one.
TEST_F(WinchControllerTest, PlannedFeedbackReportsThePlansNuNotTheMeasuredCables) {
  config_.feedback_use = FeedbackUse::kPlannedTension;
  setpoint_tbx_n_ *= 0.8f;  // the plan carries 20 % less than the sensors say
  BootToOperational();
  Cycles(4);
  const CycleRecord& r = controller_->last_cycle();
  ASSERT_TRUE(r.estimate_valid);
  // nu = w xb / tbx (21) at the planned tbx, with xb the forward model's span (tested in cable_model_test).
  const float nu_planned = config_.weight_per_length_n_per_m * r.estimated_end.span_m / setpoint_tbx_n_;
  const float nu_measured = config_.weight_per_length_n_per_m * r.estimated_end.span_m / r.horizontal_force_n;
  // The setpoint frame carries tbx in 0.1 N steps: the plan the winch sees is within 0.05 N of ours.
  EXPECT_NEAR(r.nu, nu_planned, 0.05f / setpoint_tbx_n_ * nu_planned + 1e-6f * nu_planned);
  EXPECT_GT(std::fabs(nu_planned - nu_measured), 0.1f * nu_planned);  // the two are told apart
}

class FeedbackCorrectionTest : public WinchControllerTest {
 protected:
  FeedbackCorrectionTest() { config_.feedback_direct_share = 1.0f; }
  double Expected() {
    const testing::ExactCable cable = testing::MeasuredCable(plant_, config_);
    return double(testing::LiteralUnstrainedLength(cable.horizontal_force_n, cable, config_) -
                  testing::LiteralUnstrainedLength(setpoint_tbx_n_, cable, config_));
  }
};

TEST_F(FeedbackCorrectionTest, CloseTensionsOnATautCableTakeTheDerivative) {
  setpoint_tbx_n_ = 960.0f;  // 1000 N at -0.3 rad is 955.3 N of tbx
  BootToOperational();
  Cycles(20);
  const CycleRecord& r = controller_->last_cycle();
  // Both sides are float sums near 10 m (0.95 um steps): the derivative's own error is below 1 um.
  EXPECT_NEAR(double(r.target_length_m) - double(r.setpoint_length_m), Expected(), 3e-6);
  EXPECT_NE(r.target_length_m, r.setpoint_length_m);
}

TEST_F(FeedbackCorrectionTest, FarTensionsOnASaggingCableTakeTwoEvaluations) {
  config_.weight_per_length_n_per_m = 15.0f;  // nu = 15 * 9.5 / 190 = 0.75
  config_.tension_min_n = 50.0f;
  plant_.tension.Set(200.0f);
  setpoint_tbx_n_ = 120.0f;  // r = 70 / 155: the midpoint rule would be off by millimetres
  BootToOperational();
  Cycles(20);
  const CycleRecord& r = controller_->last_cycle();
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  EXPECT_NEAR(double(r.target_length_m) - double(r.setpoint_length_m), Expected(), 3e-6);
  EXPECT_LT(r.target_length_m - r.setpoint_length_m, -0.01f);  // the measured cable is tighter: shorter
}

TEST_F(FeedbackCorrectionTest, MeasuredNuAndEtaAreThoseOfTheMeasuredCable) {
  plant_.slope.Set(0.3f);  // B above A: the larger end tension is at B, which only the forward model knows
  BootToOperational();
  Cycles(4);
  const CycleRecord& r = controller_->last_cycle();
  const testing::ExactCable cable = testing::MeasuredCable(plant_, config_);
  const double nu = double(config_.weight_per_length_n_per_m * cable.span_m / cable.horizontal_force_n);  // (21)
  const double eta = double(cable.tension_b_n / config_.axial_stiffness_n);  // (36), |tau_B| > |tau_A| here
  ASSERT_GT(double(cable.tension_b_n), 1000.5);
  // float pipeline (tangent 3 ulp, the encoder length, the forward model): within 1e-5 relative
  EXPECT_NEAR(r.nu, nu, 1e-5 * nu);
  EXPECT_NEAR(r.eta, eta, 1e-5 * eta);
}

// --- Parameters over the bus ------------------------------------------------------------------------------

TEST_F(WinchControllerTest, ParameterWriteInPreOperationalIsAppliedAndStaged) {
  Boot();
  Inject(ParameterFrame(kNode, ParameterCommand::kWrite, ParameterKey::kTensionMaxN, 4000.0f, 5));
  Cycle();
  ASSERT_EQ(sent_.parameter_responses, 1);
  EXPECT_EQ(sent_.last_parameter_response.status, protocol::ParameterStatus::kOk);
  EXPECT_EQ(sent_.last_parameter_response.sequence, 5);
  EXPECT_EQ(sent_.last_parameter_response.value, 4000.0f);
  EXPECT_EQ(controller_->config().tension_max_n, 4000.0f);
  Inject(ParameterFrame(kNode, ParameterCommand::kCommit, ParameterKey::kNone, 0.0f));
  Cycle();
  EXPECT_EQ(sent_.last_parameter_response.status, protocol::ParameterStatus::kOk);
  EXPECT_EQ(plant_.storage.commit_count(), 1u);
  plant_.storage.PowerCycle();
  float stored = 0.0f;
  ASSERT_EQ(plant_.storage.Read(static_cast<std::uint16_t>(ParameterKey::kTensionMaxN), stored), hal::Status::kOk);
  EXPECT_EQ(stored, 4000.0f);
}

TEST_F(WinchControllerTest, BadParameterValuesAreRejectedWithACode) {
  Boot();
  struct Case {
    ParameterKey key;
    float value;
    protocol::ParameterStatus status;
  };
  const Case cases[] = {
      {ParameterKey::kDrumRadiusM, -0.1f, protocol::ParameterStatus::kOutOfRange},
      {ParameterKey::kModelOrder, 4.0f, protocol::ParameterStatus::kOutOfRange},
      {ParameterKey::kModelOrder, 2.5f, protocol::ParameterStatus::kNotInteger},
      {ParameterKey::kTensionMinN, 5000.0f, protocol::ParameterStatus::kInconsistent},  // not below max
      {ParameterKey::kCableAxialStiffnessN, std::nanf(""), protocol::ParameterStatus::kNotFinite},
      {static_cast<ParameterKey>(200), 1.0f, protocol::ParameterStatus::kUnknownKey},
  };
  for (const Case& c : cases) {
    Inject(ParameterFrame(kNode, ParameterCommand::kWrite, c.key, c.value));
    Cycle();
    EXPECT_EQ(sent_.last_parameter_response.status, c.status) << static_cast<int>(c.key) << " = " << c.value;
  }
  EXPECT_EQ(controller_->counters().parameter_writes_rejected, 6u);
  EXPECT_EQ(controller_->config().drum_radius_m, WinchConfig{}.drum_radius_m);
  EXPECT_EQ(controller_->config().model_order, cable::SeriesOrder::kThirdOrder);
  float stored = 0.0f;
  EXPECT_EQ(plant_.storage.Read(static_cast<std::uint16_t>(ParameterKey::kDrumRadiusM), stored),
            hal::Status::kNotFound);
}

TEST_F(WinchControllerTest, ParameterWriteWhileOperationalIsRefused) {
  BootToOperational();
  Inject(ParameterFrame(kNode, ParameterCommand::kWrite, ParameterKey::kTensionMaxN, 4000.0f));
  Cycle();
  EXPECT_EQ(sent_.last_parameter_response.status, protocol::ParameterStatus::kWrongState);
  EXPECT_EQ(controller_->config().tension_max_n, 5000.0f);
}

TEST_F(WinchControllerTest, ParameterReadAnswersTheValue) {
  Boot();
  Inject(ParameterFrame(kNode, ParameterCommand::kRead, ParameterKey::kDrumRadiusM, 0.0f));
  Cycle();
  EXPECT_EQ(sent_.last_parameter_response.status, protocol::ParameterStatus::kOk);
  EXPECT_EQ(sent_.last_parameter_response.value, 0.0675f);
}

TEST_F(WinchControllerTest, FailedCommitIsReported) {
  Boot();
  plant_.storage.SetCommitResult(hal::Status::kInternal);
  Inject(ParameterFrame(kNode, ParameterCommand::kCommit, ParameterKey::kNone, 0.0f));
  Cycle();
  EXPECT_EQ(sent_.last_parameter_response.status, protocol::ParameterStatus::kStorageError);
}

// --- Setpoint sequence -------------------------------------------------------------------------------------

TEST_F(WinchControllerTest, DuplicatedSetpointsAreDroppedAndLostOnesCounted) {
  BootToOperational();
  setpoints_running_ = false;
  Inject(SyncFrame(100));
  Inject(SetpointFrame(kNode, 10.0f, kPlannedTbx, 100));
  Inject(SetpointFrame(kNode, 10.0f, kPlannedTbx, 100));
  Cycle();
  const std::uint32_t lost_before = controller_->counters().setpoints_lost;
  Inject(SyncFrame(103));
  Inject(SetpointFrame(kNode, 10.0f, kPlannedTbx, 103));
  Cycle();
  EXPECT_EQ(controller_->counters().setpoints_duplicated, 1u);
  EXPECT_EQ(controller_->counters().setpoints_lost - lost_before, 2u);  // 101 and 102
}

// The whole controller state is one small object, its size known when the firmware is compiled: a build
// that grows it past 1 KiB fails here, which is the test.
static_assert(sizeof(WinchController) <= 1024, "the whole controller state is one small object");

}  // namespace
}  // namespace cdpr::winch
