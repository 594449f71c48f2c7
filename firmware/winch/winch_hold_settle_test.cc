// The coordinator's settle_and_hold (its trajectory's end) under feedback brakes the drum at the low-passed
// target, not at the gauge noise of its last cycles (WinchController::BeginSettle): the drum first moves there,
// the brake comes once the position loop has closed on it, and everything that brakes at once still does
// (a fault, a plain hold command).
//
// The cable is a stiff, nearly weightless horizontal bar: L0 = xb / (1 + tbx / EA) ((32), the elastic bar),
// xb = L (1 + 1000 / EA) from the drum's length L at the steady 1000 N, so every target is known in closed
// form. The plan says 10 m at 900 N, so the steady error is 100 N; with feedback_direct_share 0.5 the
// estimator's filtered part converges to 50 N and the low-passed tbx is 900 + 100 = 1000 N.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "winch/winch_controller.h"
#include "winch_bench_test.h"

namespace cdpr::winch {
namespace {

using protocol::StateCommandCode;
using protocol::WinchState;

constexpr double kStiffnessN = 1e5;
constexpr float kPlannedN = 900.0f;

// The drum's length at rest with the target at a used tbx: L = 10 + xb (1 / (1 + used / EA) - 1 / (1 + 900 /
// EA)) with xb = L (1 + 1000 / EA), solved for L. The settle's target is computed at the drum's length of the
// hold's cycle, up to 2 mm from L: 2 mm x 1e-3 (the correction's relative size) = 2e-6 m of difference.
double TargetAt(double used_n) {
  const double relative = (1.0 + 1000.0 / kStiffnessN) *
                          (1.0 / (1.0 + used_n / kStiffnessN) - 1.0 / (1.0 + double{kPlannedN} / kStiffnessN));
  return 10.0 / (1.0 - relative);
}

class WinchHoldSettleTest : public testing::Bench {
 protected:
  // Operational at rest long enough for the 0.2 Hz estimator to converge: 3000 updates of alpha =
  // 5.0014e-3 leave (1 - alpha)^3000 = 3e-7 of its 50 N, 1.5e-5 N (1.5e-9 m on this bar).
  void SetUpAtRest(FeedbackUse use = FeedbackUse::kMeasuredTension, float direct_share = 0.5f) {
    config_.feedback_use = use;
    config_.feedback_direct_share = direct_share;
    config_.weight_per_length_n_per_m = 1e-4f;
    config_.axial_stiffness_n = static_cast<float>(kStiffnessN);
    plant_.SetSteadyCable(10.0, 1000.0f, 0.0f, config_);
    setpoint_tbx_n_ = kPlannedN;
    BootToOperational();
    Cycles(12000);
    ASSERT_EQ(controller_->state(), WinchState::kOperational);
  }
  // The gauge reads `offset_n` more for `cycles` cycles with no setpoint stream (the coordinator's plan
  // ended): the estimator takes no update, only the direct share moves the drum.
  void NoiseExcursion(float offset_n, int cycles) {
    setpoints_running_ = false;
    plant_.tension.Set(1000.0f + offset_n);
    Cycles(cycles);
  }
  // Cycles until the drum is braked, at most `limit`; how many it took.
  int CyclesToTheBrake(int limit) {
    int n = 0;
    while (!plant_.drum.GetStatus().brake_engaged && n < limit) {
      Cycle();
      ++n;
    }
    return n;
  }
  // The settle's duration the controller promises for a move from rest (docs/winch_firmware.md): 2
  // sqrt(move / a) + 5 / gain.
  double SettleS(double move_m) const {
    return 2.0 * std::sqrt(move_m / config_.acceleration_limit_m_per_s2) + 5.0 / config_.position_gain_per_s;
  }
};

// Encoder quantum (2 pi 0.0675 m / 65536 = 6.5 um) / 2, the position loop's e^-5 of a sub-mm move (3.4 um)
// and TargetAt's 2e-6 m.
constexpr double kBrakedToleranceM = 1e-5;

TEST_F(WinchHoldSettleTest, AHoldBrakesAtTheLowPassedTargetNotAtTheNoise) {
  SetUpAtRest();
  const double low_passed = TargetAt(1000.0);  // the drum's length at rest before the excursion
  EXPECT_NEAR(plant_.Length(config_), low_passed, kBrakedToleranceM);
  // +10 N on the gauge: the direct share alone moves the target by 0.5 x 10 N, to TargetAt(1005): -0.49 mm.
  NoiseExcursion(10.0f, 12);
  const double moved = plant_.Length(config_) - low_passed;
  ASSERT_LT(moved, -1e-4);  // the drum followed the noise by more than 0.1 mm
  Command(StateCommandCode::kSettleAndHold);
  EXPECT_TRUE(controller_->settling());
  EXPECT_EQ(controller_->state(), WinchState::kOperational);
  EXPECT_FALSE(plant_.drum.GetStatus().brake_engaged);
  CyclesToTheBrake(1000);
  EXPECT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_EQ(controller_->fault(), FaultCode::kNone);
  EXPECT_FALSE(controller_->settling());
  EXPECT_EQ(sent_.fault_reports, 0);
  EXPECT_NEAR(plant_.Length(config_), low_passed, kBrakedToleranceM);
}

TEST_F(WinchHoldSettleTest, TheBrakeComesWhenTheSettleSaysNotBeforeAndNotAfter) {
  SetUpAtRest();
  NoiseExcursion(10.0f, 12);
  const double reference_m = controller_->last_cycle().reference_length_m;
  const double speed = controller_->last_cycle().reference_velocity_m_per_s;
  Command(StateCommandCode::kSettleAndHold);
  const double a = config_.acceleration_limit_m_per_s2;
  const double move_m = std::fabs(TargetAt(1000.0) - reference_m) + speed * speed / (2.0 * a);
  const double settle_s = std::fabs(speed) / a + SettleS(move_m);
  // The deadline is passed in the first cycle after hold + settle_s (1 ms cycles; the hold's own is cycle 0).
  const int expected = static_cast<int>(std::floor(settle_s * 1e3)) + 1;
  EXPECT_EQ(CyclesToTheBrake(1000), expected) << settle_s;
}

TEST_F(WinchHoldSettleTest, ARepeatedSettleAndHoldNeitherBrakesEarlyNorRestarts) {
  SetUpAtRest();
  NoiseExcursion(10.0f, 12);
  Command(StateCommandCode::kSettleAndHold);
  Cycles(10);
  Command(StateCommandCode::kSettleAndHold);  // the coordinator repeats its command
  EXPECT_TRUE(controller_->settling());
  EXPECT_FALSE(plant_.drum.GetStatus().brake_engaged);
  CyclesToTheBrake(1000);
  EXPECT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_NEAR(plant_.Length(config_), TargetAt(1000.0), kBrakedToleranceM);
}

TEST_F(WinchHoldSettleTest, SetpointsWhileSettlingAreIgnoredAndDoNotPutOffTheBrake) {
  SetUpAtRest();
  NoiseExcursion(10.0f, 12);
  Command(StateCommandCode::kSettleAndHold);
  const std::uint32_t ignored = controller_->counters().setpoints_ignored;
  setpoint_length_m_ = 10.5f;  // a stream that would move the drum by 0.5 m
  setpoints_running_ = true;
  EXPECT_LT(CyclesToTheBrake(1000), 1000);
  EXPECT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_GT(controller_->counters().setpoints_ignored, ignored);
  EXPECT_NEAR(plant_.Length(config_), TargetAt(1000.0), kBrakedToleranceM);
}

TEST_F(WinchHoldSettleTest, AFaultWhileSettlingBrakesAtOnce) {
  SetUpAtRest();
  NoiseExcursion(10.0f, 12);
  Command(StateCommandCode::kSettleAndHold);
  ASSERT_TRUE(controller_->settling());
  plant_.tension.Set(50.0f);  // below tension_min_n (100 N): slack
  Cycle();
  EXPECT_FALSE(controller_->settling());
  ExpectStoppedFor(WinchState::kHold, FaultCode::kSlackCable);
}

TEST_F(WinchHoldSettleTest, APlainHoldBrakesAtOnce) {
  SetUpAtRest();
  NoiseExcursion(10.0f, 12);
  // The drum turns one more period at the speed it was commanded, then stands braked.
  const double where_m =
      plant_.Length(config_) + double{controller_->last_cycle().drum_velocity_rad_per_s} * config_.drum_radius_m * 1e-3;
  Command(StateCommandCode::kHold);  // a fault stop
  EXPECT_FALSE(controller_->settling());
  EXPECT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_TRUE(plant_.drum.GetStatus().brake_engaged);
  EXPECT_NEAR(plant_.Length(config_), where_m, 1e-9);
}

TEST_F(WinchHoldSettleTest, APlainHoldWhileSettlingBrakesAtOnce) {
  SetUpAtRest();
  NoiseExcursion(10.0f, 12);
  Command(StateCommandCode::kSettleAndHold);
  Cycles(5);
  ASSERT_TRUE(controller_->settling());
  Command(StateCommandCode::kHold);
  EXPECT_FALSE(controller_->settling());
  EXPECT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_TRUE(plant_.drum.GetStatus().brake_engaged);
}

TEST_F(WinchHoldSettleTest, PlannedFeedbackBrakesAtOnce) {
  SetUpAtRest(FeedbackUse::kPlannedTension);
  Command(StateCommandCode::kSettleAndHold);
  EXPECT_FALSE(controller_->settling());
  EXPECT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_TRUE(plant_.drum.GetStatus().brake_engaged);
}

TEST_F(WinchHoldSettleTest, WithNoFilteredShareTheHoldBrakesAtOnce) {
  SetUpAtRest(FeedbackUse::kMeasuredTension, 1.0f);  // d = 1: nothing low-passed to settle to
  Command(StateCommandCode::kSettleAndHold);
  EXPECT_FALSE(controller_->settling());
  EXPECT_TRUE(plant_.drum.GetStatus().brake_engaged);
}

// The move's bound, kSettleMoveMaxM = 2 mm, at its edges: an excursion of the gauge that moved the drum by
// just under 2 mm settles, one that moved it by just over brakes at once. On the bar dL0/dtbx = -xb / EA /
// (1 + tbx / EA)^2 = -9.9e-5 m/N, and the direct share passes half the offset.
TEST_F(WinchHoldSettleTest, AMoveUpToTwoMillimetresSettlesAndBeyondBrakesAtOnce) {
  config_.acceleration_limit_m_per_s2 = 50.0f;  // the reference reaches its target within the excursion
  for (const float offset_n : {39.0f, 42.0f}) {
    SCOPED_TRACE(offset_n);
    SetUpAtRest();
    NoiseExcursion(offset_n, 15);  // within the 20 ms setpoint timeout
    const CycleRecord& r = controller_->last_cycle();
    const double move_m =
        std::fabs(TargetAt(1000.0) - r.reference_length_m) +
        r.reference_velocity_m_per_s * r.reference_velocity_m_per_s / (2.0 * config_.acceleration_limit_m_per_s2);
    Command(StateCommandCode::kSettleAndHold);
    EXPECT_EQ(controller_->settling(), move_m <= 2e-3) << move_m;
    EXPECT_EQ(plant_.drum.GetStatus().brake_engaged, move_m > 2e-3) << move_m;
    // Both sides of the edge are exercised, within 0.1 mm of it.
    EXPECT_LT(std::fabs(move_m - 2e-3), 1e-4) << move_m;
  }
}

// The settle's length, kSettleMaxS = 2 s, at its edges: at rest (no move to speak of, at 50 m/s^2) it is
// kSettleTimeConstants / position_gain = 5 / gain, so a gain of 2.51 /s settles (1.992 s) and 2.49 /s (2.008
// s) brakes at once; a zero gain, an endless settle, brakes at once too.
TEST_F(WinchHoldSettleTest, ASettleLongerThanTwoSecondsBrakesAtOnce) {
  config_.acceleration_limit_m_per_s2 = 50.0f;
  for (const float gain_per_s : {2.51f, 2.49f, 0.0f}) {
    SCOPED_TRACE(gain_per_s);
    config_.position_gain_per_s = gain_per_s;
    SetUpAtRest();
    const bool settles = gain_per_s > 2.5f;
    Command(StateCommandCode::kSettleAndHold);
    EXPECT_EQ(controller_->settling(), settles);
    EXPECT_EQ(plant_.drum.GetStatus().brake_engaged, !settles);
  }
}

}  // namespace
}  // namespace cdpr::winch
