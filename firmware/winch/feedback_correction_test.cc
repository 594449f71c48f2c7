// The cable-state estimator alone (winch/feedback_correction.h), against values derived by hand from its
// definition: x[k] = x[k-1] + alpha (w (1 - d) e - x[k-1]), used = planned + w d e + x.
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
  float x = 0.0f;
  const float expected[] = {1050.0f, 1075.0f, 1087.5f};
  for (float used : expected) {
    x = UpdateFilteredError(100.0f, gains, x);
    EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, gains, x), used);
  }
  EXPECT_EQ(x, 87.5f);
}

TEST(FeedbackCorrection, TheDirectShareActsAtOnce) {
  // d = 0.5, alpha = 1/2, e = 100: x = 0 + 0.5 (0.5 100 - 0) = 25; used = 1000 + 50 + 25 = 1075.
  const EstimatorGains gains = MakeEstimatorGains(1.0f, 0.5f, 0.5f);
  const float x = UpdateFilteredError(100.0f, gains, 0.0f);
  EXPECT_EQ(x, 25.0f);
  EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, gains, x), 1075.0f);
  // Before any update only the direct part: 1050.
  EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, gains, 0.0f), 1050.0f);
  // d = 1: the measured tbx itself (the substitution this estimator replaced), whatever the filter holds.
  const EstimatorGains substitution = MakeEstimatorGains(1.0f, 1.0f, 0.5f);
  EXPECT_EQ(UpdateFilteredError(100.0f, substitution, 0.0f), 0.0f);
  EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, substitution, 0.0f), 1100.0f);
}

TEST(FeedbackCorrection, BlendWeighsBothParts) {
  // w 0.25, d 0.5, alpha 1/2, e = 100: direct 0.125 100 = 12.5, x = 0.5 0.125 100 = 6.25: 1018.75; e = -100
  // the same way down: 981.25.
  const EstimatorGains gains = MakeEstimatorGains(0.25f, 0.5f, 0.5f);
  EXPECT_EQ(UsedHorizontalForce(1000.0f, 100.0f, gains, UpdateFilteredError(100.0f, gains, 0.0f)), 1018.75f);
  EXPECT_EQ(UsedHorizontalForce(1000.0f, -100.0f, gains, UpdateFilteredError(-100.0f, gains, 0.0f)), 981.25f);
}

TEST(FeedbackCorrection, ASteadyErrorIsCorrectedFullyAtTheDesignBandwidth) {
  // After k updates x = (1 - d) e (1 - (1 - alpha)^k); alpha = 5.0014081e-3 (0.2 Hz, 4 ms), k = 1250 (5 s):
  // (1 - alpha)^1250 = exp(1250 ln(0.99499859)) = exp(-6.2673) = 1.8963e-3. 50 N of error with d = 0.5:
  // x = 25 (1 - 1.8963e-3) = 24.95259, used = 1000 + 25 + 24.95259.
  const EstimatorGains gains = MakeEstimatorGains(1.0f, 0.5f, EstimatorGain(0.2f, 4e-3f));
  float x = 0.0f;
  for (int k = 0; k < 1250; ++k) x = UpdateFilteredError(50.0f, gains, x);
  EXPECT_NEAR(x, 24.95259f, 2e-4f);
  EXPECT_NEAR(UsedHorizontalForce(1000.0f, 50.0f, gains, x), 1049.95259f, 3e-4f);
}

}  // namespace
}  // namespace cdpr::winch
