// A damped estimator's start (feedback_damping_gain g > 1): its step response would first go the wrong way,
// so the start's first 25 exchanges only average the tension error with the correction held at the plan,
// then the state is set so that the correction rises without a step and without a dip, as
// c_inf (1 - (1 - alpha)^k) after k exchanges (c_inf the settled correction, the cable near-linear in tbx
// over the error). g <= 1 has no dip and starts as always.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "winch/feedback_correction.h"
#include "winch/winch_controller.h"
#include "winch_bench_test.h"

namespace cdpr::winch {
namespace {

constexpr int kPrimingExchanges = 25;
// Settled: 20 s at the estimator's 0.2 Hz and its second low-pass leave under 1e-6 of the change.
constexpr int kSettleCycles = 20000;

class WinchEstimatorPrimingTest : public testing::Bench {
 protected:
  // The plan carries 155 N less tbx than the sensors say, from the start: a correction of about -5.4 mm.
  explicit WinchEstimatorPrimingTest(float damping_gain = 6.0f) {
    setpoint_tbx_n_ = 800.0f;
    config_.feedback_direct_share = 0.0f;
    config_.feedback_damping_gain = damping_gain;
  }
  // Booted, started, the streams running from the start command on; the correction of each exchange cycle
  // from the first setpoint's, `exchanges` of them.
  std::vector<double> CorrectionsFromTheStart(int exchanges) {
    Boot();
    heartbeats_running_ = true;
    Inject(testing::HeartbeatFrame(heartbeat_sequence_++ & 0x0F));
    Cycle();
    Command(protocol::StateCommandCode::kEnterOperational);
    EXPECT_EQ(controller_->state(), WinchState::kOperational);
    setpoints_running_ = true;
    std::vector<double> at_exchange;
    while (static_cast<int>(at_exchange.size()) < exchanges) {
      Cycle();
      if ((cycle_ - 1) % 4 == 0 && controller_->counters().setpoints_accepted > 0) at_exchange.push_back(Correction());
    }
    return at_exchange;
  }
};

TEST_F(WinchEstimatorPrimingTest, TheFirstExchangesHoldThePlanThenTheCorrectionRisesWithoutAStepOrADip) {
  const std::vector<double> c = CorrectionsFromTheStart(1200);
  Cycles(kSettleCycles);
  const double settled = Correction();
  ASSERT_LT(settled, -1e-3) << "the plan is 155 N below the sensors: the cable is paid in";
  for (int k = 0; k < kPrimingExchanges; ++k) EXPECT_EQ(c[static_cast<std::size_t>(k)], 0.0) << k;
  // From the primed state: x = e, x2 = (g - 1) / g e, so the output is e (1 - (1 - alpha)^k) k exchanges on.
  // The correction is L0(planned + x) - L0(planned), near-linear in x over the 155 N on this taut cable:
  // within 5 % of the closed form (the fallback test's tolerance, for the same cable).
  const double alpha = EstimatorGain(config_.feedback_bandwidth_hz, 0.004f);
  for (std::size_t k = kPrimingExchanges; k < c.size(); ++k) {
    const double n = static_cast<double>(k - kPrimingExchanges + 1);
    const double expected = settled * (1.0 - std::pow(1.0 - alpha, n));
    EXPECT_NEAR(c[k], expected, 0.05 * std::abs(expected) + 2e-6) << k << " exchanges";
    EXPECT_LE(c[k], 1e-9) << "never the wrong way, exchange " << k;
    EXPECT_LE(c[k], c[k - 1] + 2e-6) << "monotone, exchange " << k;
  }
  // The first exchange after the priming moves the target by alpha of the correction, not a step to it.
  EXPECT_LT(std::abs(c[kPrimingExchanges]), 1.5 * alpha * std::abs(settled));
}

class WinchEstimatorUndampedStartTest : public WinchEstimatorPrimingTest {
 protected:
  WinchEstimatorUndampedStartTest() : WinchEstimatorPrimingTest(0.5f) {}
};

// g = 0.5: the first exchange already takes (1 - g) alpha = 0.0025 of the 5.4 mm, 13 um (float L0 near 10 m
// resolves 1 um), and every exchange more.
TEST_F(WinchEstimatorUndampedStartTest, IsNotPrimed) {
  const std::vector<double> c = CorrectionsFromTheStart(kPrimingExchanges);
  EXPECT_LT(c[0], -5e-6) << "the correction starts at the first exchange";
  for (std::size_t k = 1; k < c.size(); ++k) EXPECT_LT(c[k], c[k - 1]) << k;
}

}  // namespace
}  // namespace cdpr::winch
