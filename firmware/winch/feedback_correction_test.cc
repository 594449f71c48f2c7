// The cable-state estimator alone (winch/feedback_correction.h), against values derived by hand from its
// definition: x[k] = x[k-1] + alpha (w (1 - d) e - x[k-1]), x2[k] = x2[k-1] + alpha (x[k] - x2[k-1]),
// used = planned + w d e + (1 - g) x + g x2.
#include "winch/feedback_correction.h"

#include <gtest/gtest.h>

namespace cdpr::winch {
namespace {

TEST(EstimatorGain, IsOmegaTOverOnePlusOmegaT) {
  // omega T = 1 (159.15494 Hz at 1 ms): 1/2.
  EXPECT_NEAR(EstimatorGain(159.15494f, 1e-3f), 0.5f, 1e-6f);
  // The design point, updated every 4 ms exchange: 2 pi 0.2 Hz 4 ms = 5.0265482e-3, / 1.0050265 = 5.0014081e-3.
  EXPECT_NEAR(EstimatorGain(0.2f, 4e-3f), 5.0014081e-3f, 1e-9f);
  // The parameter's edges (0.001 .. 1000 Hz) at 4 ms stay inside (0, 1): 2.5132741e-5 (1 - 2.5132741e-5) =
  // 2.5132109e-5, and 25.132741 / 26.132741 = 0.9617338.
  EXPECT_NEAR(EstimatorGain(0.001f, 4e-3f), 2.5132109e-5f, 5e-12f);
  EXPECT_NEAR(EstimatorGain(1000.0f, 4e-3f), 0.9617338f, 1e-6f);
}

TEST(EstimatorGainsOf, WeighMeasuredFeedbackFullyAndBlendByItsShare) {
  WinchConfig c;
  c.feedback_blend = 0.25f;
  c.feedback_direct_share = 0.75f;
  c.feedback_bandwidth_hz = 159.15494f;
  c.feedback_use = FeedbackUse::kMeasuredTension;
  EstimatorGains g = EstimatorGainsOf(c, 1e-3f);
  EXPECT_EQ(g.direct, 0.75f);
  EXPECT_EQ(g.filtered, 0.25f);
  EXPECT_NEAR(g.alpha, 0.5f, 1e-6f);
  c.feedback_use = FeedbackUse::kBlend;
  g = EstimatorGainsOf(c, 1e-3f);
  EXPECT_EQ(g.direct, 0.25f * 0.75f);
  EXPECT_EQ(g.filtered, 0.25f * 0.25f);
}

TEST(FeedbackCorrection, TheFilteredPartApproachesTheErrorStepByStep) {
  // e = 100 N, alpha = 1/2, no direct share: x = 50, 75, 87.5; used = 1050, 1075, 1087.5.
  const EstimatorGains gains = MakeEstimatorGains(1.0f, 0.0f, 0.5f);
  EstimatorState x;
  const float expected[] = {1050.0f, 1075.0f, 1087.5f};
  for (float used : expected) {
    x = UpdateEstimator(100.0f, gains, x);
    EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, gains, x), used);
  }
  EXPECT_EQ(x.filtered_n, 87.5f);
}

TEST(FeedbackCorrection, TheDirectShareActsAtOnce) {
  // d = 0.5, alpha = 1/2, e = 100: x = 0 + 0.5 (0.5 100 - 0) = 25; used = 1000 + 50 + 25 = 1075.
  const EstimatorGains gains = MakeEstimatorGains(1.0f, 0.5f, 0.5f);
  const EstimatorState x = UpdateEstimator(100.0f, gains, EstimatorState{});
  EXPECT_EQ(x.filtered_n, 25.0f);
  EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, gains, x), 1075.0f);
  // Before any update only the direct part: 1050.
  EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, gains, EstimatorState{}), 1050.0f);
  // d = 1: the measured tbx itself (the substitution this estimator replaced), whatever the filter holds.
  const EstimatorGains substitution = MakeEstimatorGains(1.0f, 1.0f, 0.5f);
  const EstimatorState none = UpdateEstimator(100.0f, substitution, EstimatorState{});
  EXPECT_EQ(none.used_n, 0.0f);
  EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, substitution, none), 1100.0f);
}

TEST(FeedbackCorrection, BlendWeighsBothParts) {
  // w 0.25, d 0.5, alpha 1/2, e = 100: direct 0.125 100 = 12.5, x = 0.5 0.125 100 = 6.25: 1018.75; e = -100
  // the same way down: 981.25.
  const EstimatorGains gains = MakeEstimatorGains(0.25f, 0.5f, 0.5f);
  EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, gains, UpdateEstimator(100.0f, gains, EstimatorState{})), 1018.75f);
  EXPECT_EQ(UsedHorizontalForce(1000.0f, -100.0f, gains, UpdateEstimator(-100.0f, gains, EstimatorState{})), 981.25f);
}

TEST(FeedbackCorrection, ASteadyErrorIsCorrectedFullyAtTheDesignBandwidth) {
  // After k updates x = (1 - d) e (1 - (1 - alpha)^k); alpha = 5.0014081e-3 (0.2 Hz, 4 ms), k = 1250 (5 s):
  // (1 - alpha)^1250 = exp(1250 ln(0.99499859)) = exp(-6.2673) = 1.8963e-3. 50 N of error with d = 0.5:
  // x = 25 (1 - 1.8963e-3) = 24.95259, used = 1000 + 25 + 24.95259.
  const EstimatorGains gains = MakeEstimatorGains(1.0f, 0.5f, EstimatorGain(0.2f, 4e-3f));
  EstimatorState x;
  for (int k = 0; k < 1250; ++k) x = UpdateEstimator(50.0f, gains, x);
  EXPECT_NEAR(x.filtered_n, 24.95259f, 2e-4f);
  EXPECT_NEAR(UsedHorizontalForce(1000.0f, 50.0f, gains, x), 1049.95259f, 3e-4f);
}

TEST(FeedbackDamping, TheSecondLowPassFollowsTheFirst) {
  // g = 2, alpha = 1/2, d = 0, e = 100: x = 50, 75, 87.5; x2 = 25, 50, 68.75; used part (1 - g) x + g x2 =
  // 2 x2 - x = 0, 25, 50.
  const EstimatorGains gains = MakeEstimatorGains(1.0f, 0.0f, 0.5f, 2.0f);
  EstimatorState x;
  const float second[] = {25.0f, 50.0f, 68.75f};
  const float used[] = {1000.0f, 1025.0f, 1050.0f};
  for (int k = 0; k < 3; ++k) {
    x = UpdateEstimator(100.0f, gains, x);
    EXPECT_EQ(x.second_n, second[k]);
    EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, gains, x), used[k]);
  }
}

TEST(FeedbackDamping, AboveOneTheCableFirstGivesWay) {
  // g = 4, one update of e = 100 (alpha 1/2): x = 50, x2 = 25, used part 50 + 4 (25 - 50) = -50: a tension
  // above the plan first lengthens the cable (the winch takes energy out), only later shortens it.
  const EstimatorGains gains = MakeEstimatorGains(1.0f, 0.0f, 0.5f, 4.0f);
  const EstimatorState x = UpdateEstimator(100.0f, gains, EstimatorState{});
  EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, gains, x), 950.0f);
  // Just above g = 1 the first response is already below the plain low-pass's: 50 + 1.0625 (25 - 50) = 23.4375.
  const EstimatorGains edge = MakeEstimatorGains(1.0f, 0.0f, 0.5f, 1.0625f);
  EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, edge, UpdateEstimator(100.0f, edge, EstimatorState{})), 1023.4375f);
}

TEST(FeedbackDamping, ASteadyErrorIsStillCorrectedFully) {
  // Both low-passes converge to (1 - d) e whatever g: with alpha 1/2 after 64 updates (2^-64 of the error
  // and 64 2^-65 of it left, below a float's resolution at 100 N) the used part is e.
  for (float g : {0.0f, 1.0f, 2.0f, 10.0f}) {
    const EstimatorGains gains = MakeEstimatorGains(1.0f, 0.0f, 0.5f, g);
    EstimatorState x;
    for (int k = 0; k < 64; ++k) x = UpdateEstimator(100.0f, gains, x);
    EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, gains, x), 1100.0f) << "g " << g;
  }
}

TEST(FeedbackDamping, ZeroIsThePlainLowPassBitForBit) {
  // g = 0 must not change a single float of the runs designed without it: used part x + 0 (x2 - x) = x.
  const EstimatorGains plain = MakeEstimatorGains(1.0f, 0.5f, EstimatorGain(0.2f, 4e-3f));
  EstimatorState x;
  float reference = 0.0f;
  const float errors[] = {37.25f, -1.0e-3f, 1234.5f, -0.3f, 7.0e4f, -6.5e4f};
  for (int k = 0; k < 600; ++k) {
    const float e = errors[k % 6];
    x = UpdateEstimator(e, plain, x);
    reference = reference + plain.alpha * (plain.filtered * e - reference);
    ASSERT_EQ(x.used_n, reference) << k;
  }
}

TEST(EstimatorGainsOf, CarryTheDampingGain) {
  WinchConfig c;
  c.feedback_damping_gain = 6.0f;
  EXPECT_EQ(EstimatorGainsOf(c, 4e-3f).damping, 6.0f);
  EXPECT_EQ(EstimatorGainsOf(WinchConfig{}, 4e-3f).damping, 0.0f);
}

}  // namespace
}  // namespace cdpr::winch
