// feedback_use written to planned tension while the winch runs: the coordinator's fallback for a gauge it no
// longer trusts. Taken at the next exchange cycle without a step in the target, the correction then fades
// out at the estimator's rate (against the correction's closed form e^(-omega t)), a settle_and_hold brakes
// at once, the way back to the gauge is refused while the drum may move, and the write is stored.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "winch/feedback_correction.h"
#include "winch/winch_controller.h"
#include "winch_bench_test.h"

namespace cdpr::winch {
namespace {

using protocol::ParameterCommand;
using protocol::ParameterKey;
using protocol::ParameterStatus;
using protocol::StateCommandCode;
using testing::ParameterFrame;

constexpr float kPlanned = static_cast<float>(FeedbackUse::kPlannedTension);
constexpr std::uint16_t kFeedbackUseKey = static_cast<std::uint16_t>(ParameterKey::kFeedbackUse);
// Two float targets near 10 m that exact arithmetic leaves equal differ by at most the rounding of each.
constexpr double kRoundingM = 2e-6;
// Settled: 10 s at the estimator's 0.2 Hz leave e^(-2 pi 0.2 10) = 3.5e-6 of its state's change.
constexpr int kSettleCycles = 10000;

class WinchFallbackWriteTest : public testing::Bench {
 protected:
  // The plan carries 155 N less tbx than the sensors say: a correction of about -5.4 mm.
  WinchFallbackWriteTest() { setpoint_tbx_n_ = 800.0f; }

  ParameterStatus Write(ParameterKey key, float value) { return WriteParameter(key, value); }
  bool IsExchangeCycle() const { return (cycle_ - 1) % 4 == 0; }  // the cycle just run took a Sync
};

class WinchFallbackWriteFeedbackTest : public WinchFallbackWriteTest,
                                       public ::testing::WithParamInterface<FeedbackUse> {
 protected:
  WinchFallbackWriteFeedbackTest() { config_.feedback_use = GetParam(); }
};

INSTANTIATE_TEST_SUITE_P(MeasuredAndBlend, WinchFallbackWriteFeedbackTest,
                         ::testing::Values(FeedbackUse::kMeasuredTension, FeedbackUse::kBlend));

TEST_P(WinchFallbackWriteFeedbackTest, WhileTrackingFadesTheCorrectionOutWithoutAStep) {
  BootToOperational();
  Cycles(kSettleCycles);
  const float weight = GetParam() == FeedbackUse::kBlend ? config_.feedback_blend : 1.0f;
  ASSERT_EQ(controller_->feedback_weight_in_force(), weight);
  const double settled = Correction();
  ASSERT_LT(settled, -1e-3) << "the plan is 155 N below the sensors: the cable is paid in";

  while (cycle_ % 4 != 2) Cycle();  // written between two Syncs: taken in the next exchange cycle
  double previous = controller_->last_cycle().target_length_m;
  ASSERT_EQ(Write(ParameterKey::kFeedbackUse, kPlanned), ParameterStatus::kOk);
  EXPECT_EQ(sent_.last_parameter_response.value, kPlanned);
  EXPECT_EQ(controller_->config().feedback_use, FeedbackUse::kPlannedTension);
  std::vector<double> at_exchange;  // the correction in each exchange cycle from the one that took the write
  for (int i = 0; i < 4000; ++i) {
    const double target = controller_->last_cycle().target_length_m;
    const double step = std::abs(target - previous);
    previous = target;
    if (!at_exchange.empty() || IsExchangeCycle()) {
      if (at_exchange.empty()) {
        // The cycle that takes it commands what the gauge's correction would have: only rounding apart.
        EXPECT_EQ(controller_->feedback_weight_in_force(), 0.0f);
        EXPECT_LE(step, kRoundingM) << "the fallback's cycle";
      }
      if (IsExchangeCycle()) at_exchange.push_back(Correction());
    }
    if (!IsExchangeCycle()) {
      EXPECT_LE(step, kRoundingM) << "cycle " << i << " between exchanges";
    }
    Cycle();
  }
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  ASSERT_GE(at_exchange.size(), 990u);
  // Each exchange takes alpha of what is left: after k of them (1 - alpha)^k of the correction remains. The
  // correction is L0(planned + x) - L0(planned), near-linear in x on this taut cable (the sag's share of
  // dL0/dtbx changes by a few percent over the 155 N): within 5 % of the closed form.
  const double alpha = EstimatorGain(config_.feedback_bandwidth_hz, 0.004f);
  const double start = at_exchange.front();
  EXPECT_NEAR(start, settled, 1e-5) << "the fallback starts from the correction in force";
  for (std::size_t k : {std::size_t{50}, std::size_t{250}, std::size_t{500}, std::size_t{990}}) {
    const double expected = start * std::pow(1.0 - alpha, double(k));
    EXPECT_NEAR(at_exchange[k], expected, 0.05 * std::abs(expected) + kRoundingM) << k << " exchanges";
  }
  for (std::size_t k = 1; k < at_exchange.size(); ++k) {
    EXPECT_LE(std::abs(at_exchange[k]), std::abs(at_exchange[k - 1]) + kRoundingM) << k;
  }
  Cycles(kSettleCycles);
  EXPECT_LE(std::abs(Correction()), 1e-8 + kRoundingM) << "the plan alone";
}

TEST_P(WinchFallbackWriteFeedbackTest, ASettleAndHoldAfterItBrakesAtOnce) {
  BootToOperational();
  Cycles(kSettleCycles);
  ASSERT_EQ(Write(ParameterKey::kFeedbackUse, kPlanned), ParameterStatus::kOk);
  Cycles(8);
  Command(StateCommandCode::kSettleAndHold);
  EXPECT_EQ(controller_->state(), WinchState::kHold) << "no gauge to settle on";
  EXPECT_FALSE(controller_->settling());
  // The next start follows the plan from its first cycle.
  Command(StateCommandCode::kEnterOperational);
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  Cycles(400);
  EXPECT_EQ(controller_->feedback_weight_in_force(), 0.0f);
  EXPECT_EQ(Correction(), 0.0);
}

TEST_P(WinchFallbackWriteFeedbackTest, TogetherWithAStiffnessWriteBothAreTakenInOneExchangeCycle) {
  BootToOperational();
  Cycles(kSettleCycles);
  while (cycle_ % 4 != 1) Cycle();
  const double before = controller_->last_cycle().target_length_m;
  ASSERT_EQ(Write(ParameterKey::kCableAxialStiffnessN, 250000.0f), ParameterStatus::kOk);
  ASSERT_EQ(Write(ParameterKey::kFeedbackUse, kPlanned), ParameterStatus::kOk);
  ASSERT_FALSE(IsExchangeCycle());
  Cycles(2);
  ASSERT_TRUE(IsExchangeCycle());
  EXPECT_EQ(controller_->axial_stiffness_in_force_n(), 250000.0f);
  EXPECT_EQ(controller_->feedback_weight_in_force(), 0.0f);
  EXPECT_LE(std::abs(controller_->last_cycle().target_length_m - before), 2 * kRoundingM);
}

TEST_P(WinchFallbackWriteFeedbackTest, BackToTheGaugeIsRefusedWhileTheDrumMayMove) {
  BootToOperational();
  Cycles(100);
  const float weight = controller_->feedback_weight_in_force();
  for (FeedbackUse back : {FeedbackUse::kMeasuredTension, FeedbackUse::kBlend}) {
    EXPECT_EQ(Write(ParameterKey::kFeedbackUse, static_cast<float>(back)), ParameterStatus::kWrongState);
    EXPECT_TRUE(std::isnan(sent_.last_parameter_response.value)) << "refused by the state: no value";
  }
  EXPECT_EQ(controller_->config().feedback_use, GetParam());
  Cycles(8);
  EXPECT_EQ(controller_->feedback_weight_in_force(), weight);
  ASSERT_EQ(Write(ParameterKey::kFeedbackUse, kPlanned), ParameterStatus::kOk);
  Command(StateCommandCode::kHold);
  ASSERT_EQ(controller_->state(), WinchState::kHold);
  EXPECT_EQ(Write(ParameterKey::kFeedbackUse, static_cast<float>(GetParam())), ParameterStatus::kWrongState);
  EXPECT_EQ(controller_->config().feedback_use, FeedbackUse::kPlannedTension);
}

TEST_F(WinchFallbackWriteTest, InHoldIsTakenAtOnceAndTheNextStartFollowsThePlan) {
  BootToOperational();
  Cycles(kSettleCycles);
  ASSERT_LT(Correction(), -1e-3);
  Command(StateCommandCode::kHold);
  ASSERT_EQ(Write(ParameterKey::kFeedbackUse, kPlanned), ParameterStatus::kOk);
  EXPECT_EQ(controller_->feedback_weight_in_force(), 0.0f);
  EXPECT_TRUE(plant_.drum.GetStatus().brake_engaged);
  Command(StateCommandCode::kEnterOperational);
  ASSERT_EQ(controller_->state(), WinchState::kOperational);
  Cycles(kSettleCycles);
  EXPECT_EQ(Correction(), 0.0);
}

TEST_F(WinchFallbackWriteTest, WithPlannedFeedbackChangesNothing) {
  config_.feedback_use = FeedbackUse::kPlannedTension;
  BootToOperational();
  Cycles(100);
  EXPECT_EQ(Write(ParameterKey::kFeedbackUse, kPlanned), ParameterStatus::kOk);
  Cycles(8);
  EXPECT_EQ(controller_->state(), WinchState::kOperational);
  EXPECT_EQ(Correction(), 0.0);
}

TEST_F(WinchFallbackWriteTest, IsStagedLikeEveryWriteAndRefusedBeforeOperation) {
  Boot();
  ASSERT_EQ(controller_->state(), WinchState::kPreOperational);
  // Pre-operational takes every key, the gauge's feedback too (the drum is stopped).
  EXPECT_EQ(Write(ParameterKey::kFeedbackUse, static_cast<float>(FeedbackUse::kBlend)), ParameterStatus::kOk);
  EXPECT_EQ(Write(ParameterKey::kFeedbackUse, static_cast<float>(FeedbackUse::kMeasuredTension)), ParameterStatus::kOk);
  BootToOperational();
  Cycles(100);
  ASSERT_EQ(Write(ParameterKey::kFeedbackUse, kPlanned), ParameterStatus::kOk);
  float stored = -1.0f;
  ASSERT_EQ(plant_.storage.Read(kFeedbackUseKey, stored), hal::Status::kOk);
  EXPECT_EQ(stored, kPlanned);
}

TEST_F(WinchFallbackWriteTest, ABadValueIsRefusedAndChangesNothing) {
  BootToOperational();
  Cycles(100);
  for (float bad : {3.0f, -1.0f, 0.5f, std::nanf("")}) {
    EXPECT_NE(Write(ParameterKey::kFeedbackUse, bad), ParameterStatus::kOk) << bad;
    EXPECT_EQ(controller_->config().feedback_use, FeedbackUse::kMeasuredTension) << bad;
  }
  EXPECT_EQ(controller_->feedback_weight_in_force(), 1.0f);
}

}  // namespace
}  // namespace cdpr::winch
