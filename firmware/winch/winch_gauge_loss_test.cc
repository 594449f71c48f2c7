// A tension gauge that stops delivering readings (stuck converter, dead bus to the gauge, readings that are no
// number, a driver's error) while the winch runs, with gauge_loss_fallback 1: the winch goes on with planned
// tension instead of faulting. Exactly at the sensor
// timeout it reports tension_gauge_lost once and stays operational; the correction in force fades out from
// the next exchange cycle without a step (as the coordinator's written fallback does); a hold and the next
// start keep planned tension; the gauge coming back changes nothing until the node restarts. With the key 0
// the stale gauge is the fault it always was.
#include <gtest/gtest.h>

#include <cmath>

#include "winch/winch_controller.h"
#include "winch_bench_test.h"

namespace cdpr::winch {
namespace {

using protocol::ParameterKey;
using protocol::ParameterStatus;
using protocol::StateCommandCode;

constexpr std::int64_t kSensorTimeoutNs = 5'000'000;  // WinchConfig's sensor_timeout_s
// Two float targets near 10 m that exact arithmetic leaves equal differ by at most the rounding of each.
constexpr double kRoundingM = 2e-6;
constexpr int kSettleCycles = 10000;  // 10 s at the estimator's 0.2 Hz

class WinchGaugeLossTest : public testing::Bench, public ::testing::WithParamInterface<FeedbackUse> {
 protected:
  // The plan carries 155 N less tbx than the sensors say: a correction of about -5.4 mm in force.
  WinchGaugeLossTest() {
    setpoint_tbx_n_ = 800.0f;
    config_.feedback_use = GetParam();
    config_.gauge_loss_fallback = 1.0f;
  }
  int GaugeLostReports() const {
    int n = 0;
    for (const protocol::FaultReport& r : sent_.FaultReports()) n += r.fault_code == FaultCode::kTensionGaugeLost;
    return n;
  }
  // Stops the gauge; returns the instant of its last sample (the cycle before).
  std::int64_t StopTheGauge() {
    const std::int64_t last_sample = Now();
    plant_.tension.SetResult(hal::Status::kUnavailable);
    return last_sample;
  }
  // Stops the gauge and runs until the winch has gone on without it (the 5 ms timeout and a few cycles).
  void LoseTheGauge() {
    StopTheGauge();
    Cycles(10);
    ASSERT_TRUE(controller_->tension_gauge_lost());
  }
  // Operational, the gauge reads `reading_n` from the next cycle on: in that cycle the winch raises `code` (a
  // fault or a hold), and the gauge is not lost.
  void ExpectAFaultFrom(float reading_n, FaultCode code) {
    BootToOperational();
    Cycles(100);
    plant_.tension.Set(reading_n);
    Cycle();
    EXPECT_EQ(controller_->fault(), code) << protocol::Name(controller_->fault());
    EXPECT_FALSE(controller_->tension_gauge_lost());
    EXPECT_EQ(GaugeLostReports(), 0);
  }
  // Operational, the gauge reads `reading_n` with `status` from the next cycle on: lost in that cycle, reported
  // once with a NaN detail (the silence's age is for a silent gauge), and the winch goes on with no tension
  // fault counted.
  void ExpectALossFrom(float reading_n, hal::Status status) {
    BootToOperational();
    Cycles(100);
    plant_.tension.Set(reading_n);
    plant_.tension.SetResult(status);
    Cycle();
    EXPECT_TRUE(controller_->tension_gauge_lost());
    ASSERT_EQ(GaugeLostReports(), 1);
    EXPECT_TRUE(std::isnan(sent_.FaultReports().back().detail)) << "no silence to tell";
    Cycles(100);
    EXPECT_EQ(controller_->state(), WinchState::kOperational);
    EXPECT_EQ(controller_->fault(), FaultCode::kNone);
    EXPECT_EQ(GaugeLostReports(), 1) << "an invalid reading every cycle is reported once";
    for (const FaultCode code :
         {FaultCode::kTensionOutOfRange, FaultCode::kTensionNotFinite, FaultCode::kTensionSensorFault}) {
      EXPECT_EQ(controller_->fault_counters().count(code), 0) << static_cast<int>(code);
    }
  }
};

INSTANTIATE_TEST_SUITE_P(MeasuredAndBlend, WinchGaugeLossTest,
                         ::testing::Values(FeedbackUse::kMeasuredTension, FeedbackUse::kBlend));

TEST_P(WinchGaugeLossTest, AtTheTimeoutReportsItOnceAndGoesOnOperational) {
  BootToOperational();
  Cycles(kSettleCycles);
  const std::int64_t last_sample = StopTheGauge();
  while (Now() < last_sample + kSensorTimeoutNs) Cycle();
  EXPECT_FALSE(controller_->tension_gauge_lost()) << "the last sample is 5 ms old: not yet";
  EXPECT_EQ(GaugeLostReports(), 0);
  Cycle();
  EXPECT_TRUE(controller_->tension_gauge_lost());
  ASSERT_EQ(sent_.FaultReports().size(), 1u);
  const protocol::FaultReport report = sent_.FaultReports()[0];
  EXPECT_EQ(report.fault_code, FaultCode::kTensionGaugeLost);
  EXPECT_TRUE(report.active);
  EXPECT_EQ(report.state, WinchState::kOperational);
  EXPECT_FLOAT_EQ(report.detail, 0.006f) << "how long the gauge has been silent";
  EXPECT_EQ(controller_->config().feedback_use, FeedbackUse::kPlannedTension);
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kTensionGaugeLost), 1);
  EXPECT_EQ(controller_->fault_counters().count(FaultCode::kTensionSensorStale), 0);

  Cycles(2000);
  EXPECT_EQ(controller_->state(), WinchState::kOperational);
  EXPECT_EQ(controller_->fault(), FaultCode::kNone);
  EXPECT_EQ(GaugeLostReports(), 1) << "reported once";
  EXPECT_FALSE(sent_.last_feedback.fault_active);
  EXPECT_EQ(controller_->feedback_weight_in_force(), 0.0f);
  EXPECT_FALSE(plant_.drum.GetStatus().brake_engaged);
}

TEST_P(WinchGaugeLossTest, TheCorrectionFadesFromTheNextExchangeWithoutAStep) {
  BootToOperational();
  Cycles(kSettleCycles);
  const double settled = Correction();
  ASSERT_LT(settled, -1e-3);
  const std::int64_t last_sample = StopTheGauge();
  double previous = controller_->last_cycle().target_length_m;
  double largest_step = 0;
  while (!controller_->tension_gauge_lost()) {
    Cycle();
    largest_step = std::fmax(largest_step, std::abs(controller_->last_cycle().target_length_m - previous));
    previous = controller_->last_cycle().target_length_m;
  }
  EXPECT_EQ(Now(), last_sample + kSensorTimeoutNs + kPeriodNs);
  for (int i = 0; i < 4000; ++i) {
    Cycle();
    largest_step = std::fmax(largest_step, std::abs(controller_->last_cycle().target_length_m - previous));
    previous = controller_->last_cycle().target_length_m;
  }
  // 4 s at 0.2 Hz: e^(-2 pi 0.2 4) = 0.0066 of the correction is left. The largest step is one exchange's
  // share of the fading correction, alpha x 5.4 mm (alpha = 0.005 at 250 Hz): about 27 um, never the 5.4 mm.
  EXPECT_LT(std::abs(Correction()), 0.01 * std::abs(settled));
  EXPECT_LT(largest_step, 0.006 * std::abs(settled) + kRoundingM);
  Cycles(kSettleCycles);
  EXPECT_LE(std::abs(Correction()), 1e-8 + kRoundingM) << "the plan alone";
}

TEST_P(WinchGaugeLossTest, AHoldAndTheNextStartKeepPlannedTensionAndTheGaugeComingBackChangesNothing) {
  BootToOperational();
  Cycles(kSettleCycles);
  LoseTheGauge();
  Command(StateCommandCode::kSettleAndHold);
  EXPECT_EQ(controller_->state(), WinchState::kHold) << "no gauge to settle on: brakes at once";
  Cycles(200);
  EXPECT_EQ(controller_->state(), WinchState::kHold) << "a silent gauge in hold is no fault either";
  Command(StateCommandCode::kEnterOperational);
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  plant_.tension.SetResult(hal::Status::kOk);  // the gauge delivers again
  Cycles(400);
  EXPECT_EQ(controller_->state(), WinchState::kOperational);
  EXPECT_TRUE(controller_->tension_gauge_lost());
  EXPECT_EQ(controller_->feedback_weight_in_force(), 0.0f);
  EXPECT_EQ(Correction(), 0.0);
  EXPECT_EQ(GaugeLostReports(), 1);
}

TEST_P(WinchGaugeLossTest, InHoldItIsTakenAtOnce) {
  BootToOperational();
  Cycles(100);
  Command(StateCommandCode::kHold);
  ASSERT_EQ(controller_->state(), WinchState::kHold);
  StopTheGauge();
  Cycles(10);
  EXPECT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_TRUE(controller_->tension_gauge_lost());
  EXPECT_EQ(controller_->feedback_weight_in_force(), 0.0f);
  ASSERT_EQ(GaugeLostReports(), 1);
  EXPECT_EQ(sent_.FaultReports().back().state, WinchState::kHold);
}

// A reset_node forgets the loss; planned tension stays in the configuration (as a written fallback does)
// until feedback_use is written back where the drum is stopped.
TEST_P(WinchGaugeLossTest, AResetNodeForgetsTheLossAndPlannedTensionStays) {
  BootToOperational();
  LoseTheGauge();
  Command(StateCommandCode::kHold);
  plant_.tension.SetResult(hal::Status::kOk);  // the gauge repaired
  Command(StateCommandCode::kResetNode);
  Cycle();
  ASSERT_EQ(controller_->state(), WinchState::kPreOperational);
  EXPECT_FALSE(controller_->tension_gauge_lost());
  EXPECT_EQ(controller_->config().feedback_use, FeedbackUse::kPlannedTension);
  EXPECT_EQ(WriteParameter(ParameterKey::kFeedbackUse, static_cast<float>(GetParam())), ParameterStatus::kOk);
  Command(StateCommandCode::kEnterOperational);
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  Cycles(100);
  EXPECT_GT(controller_->feedback_weight_in_force(), 0.0f) << "the gauge in use again";
}

TEST_P(WinchGaugeLossTest, TheSlopeSensorFallingSilentAfterItIsStillAFault) {
  BootToOperational();
  LoseTheGauge();
  plant_.slope.SetResult(hal::Status::kUnavailable);
  Cycles(10);
  EXPECT_EQ(controller_->state(), WinchState::kFault);
  EXPECT_EQ(controller_->fault(), FaultCode::kSlopeSensorStale);
}

TEST_P(WinchGaugeLossTest, TheDrumOutsideItsLengthRangeIsStillAFault) {
  BootToOperational();
  LoseTheGauge();
  plant_.SetLength(config_.length_max_m + 0.01, config_);
  Cycle();
  EXPECT_EQ(controller_->state(), WinchState::kFault);
  EXPECT_EQ(controller_->fault(), FaultCode::kEncoderFault);
}

// A gauge that delivers a reading that is no number, or an error, is as lost as a silent one: the loss is
// reported in that cycle and the winch goes on.
TEST_P(WinchGaugeLossTest, AReadingNotFiniteIsALoss) { ExpectALossFrom(INFINITY, hal::Status::kOk); }
TEST_P(WinchGaugeLossTest, ANaNReadingIsALoss) { ExpectALossFrom(NAN, hal::Status::kOk); }
TEST_P(WinchGaugeLossTest, ASensorErrorIsALoss) { ExpectALossFrom(1000.0f, hal::Status::kInternal); }

// A finite reading out of the gauge's range is still the fault it is without the key: below 0 it may be a
// slack cable read with the gauge's offset, above the range an overload. At the range's edges: 0 N and
// tension_sensor_max_n are in it (the winch's own slack and over-tension holds), just outside is the fault.
TEST_P(WinchGaugeLossTest, AReadingJustBelowItsRangeIsStillAFault) {
  ExpectAFaultFrom(-0.01f, FaultCode::kTensionOutOfRange);
}
TEST_P(WinchGaugeLossTest, AReadingAtTheBottomOfItsRangeIsASlackCable) {
  ExpectAFaultFrom(0.0f, FaultCode::kSlackCable);
}
TEST_P(WinchGaugeLossTest, AReadingJustAboveItsRangeIsStillAFault) {
  ExpectAFaultFrom(config_.tension_sensor_max_n * (1.0f + 1e-6f), FaultCode::kTensionOutOfRange);
}
TEST_P(WinchGaugeLossTest, AReadingAtTheTopOfItsRangeIsAnOverTension) {
  ExpectAFaultFrom(config_.tension_sensor_max_n, FaultCode::kOverTension);
}

// After the loss a reading in its range is used again: one below tension_min_n is the slack cable it says.
TEST_P(WinchGaugeLossTest, AfterTheLossAReadingThatComesBackIsCheckedAgain) {
  BootToOperational();
  LoseTheGauge();
  plant_.tension.SetResult(hal::Status::kOk);
  plant_.tension.Set(config_.tension_min_n - 1.0f);
  Cycle();
  EXPECT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_EQ(controller_->fault(), FaultCode::kSlackCable);
}

// A lost gauge reading no number every cycle hides no other sensor's fault.
TEST_P(WinchGaugeLossTest, TheSlopeOutOfItsRangeIsStillAFaultBesideALostGaugesBadReadings) {
  BootToOperational();
  plant_.tension.Set(NAN);
  Cycle();
  ASSERT_TRUE(controller_->tension_gauge_lost());
  Cycle();
  plant_.slope.Set(config_.slope_max_rad + 0.1f);
  Cycle();
  EXPECT_EQ(controller_->state(), WinchState::kFault);
  EXPECT_EQ(controller_->fault(), FaultCode::kSlopeOutOfRange);
}

class WinchGaugeLossOffTest : public testing::Bench {};

TEST_F(WinchGaugeLossOffTest, ZeroKeepsTheStaleGaugeAFault) {
  ASSERT_EQ(config_.gauge_loss_fallback, 0.0f) << "the default";
  BootToOperational();
  plant_.tension.SetResult(hal::Status::kUnavailable);
  Cycles(10);
  EXPECT_EQ(controller_->state(), WinchState::kFault);
  EXPECT_EQ(controller_->fault(), FaultCode::kTensionSensorStale);
  EXPECT_FALSE(controller_->tension_gauge_lost());
}

TEST_F(WinchGaugeLossOffTest, ZeroKeepsAReadingOutOfRangeAFault) {
  BootToOperational();
  plant_.tension.Set(-0.5f);
  Cycle();
  EXPECT_EQ(controller_->state(), WinchState::kFault);
  EXPECT_EQ(controller_->fault(), FaultCode::kTensionOutOfRange);
  EXPECT_FALSE(controller_->tension_gauge_lost());
}

TEST(WinchGaugeLossKeyTest, TheKeyTakesZeroAndOneOnly) {
  WinchConfig c;
  EXPECT_EQ(SetParameter(c, ParameterKey::kGaugeLossFallback, 1.0f), ParameterStatus::kOk);
  EXPECT_EQ(c.gauge_loss_fallback, 1.0f);
  EXPECT_EQ(SetParameter(c, ParameterKey::kGaugeLossFallback, 0.5f), ParameterStatus::kNotInteger);
  EXPECT_EQ(SetParameter(c, ParameterKey::kGaugeLossFallback, 2.0f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(SetParameter(c, ParameterKey::kGaugeLossFallback, -1.0f), ParameterStatus::kOutOfRange);
  EXPECT_EQ(SetParameter(c, ParameterKey::kGaugeLossFallback, std::nanf("")), ParameterStatus::kNotFinite);
  EXPECT_EQ(c.gauge_loss_fallback, 1.0f) << "unchanged by the refusals";
}

}  // namespace
}  // namespace cdpr::winch
