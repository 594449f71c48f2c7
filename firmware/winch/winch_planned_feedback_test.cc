// Planned feedback (feedback_use 0) evaluates (31) at the coordinator's tbx, so the model-validity figures
// it reports are those of the planned cable, not of the measured one.
#include <gtest/gtest.h>

#include "winch/winch_controller.h"
#include "winch_bench_test.h"

namespace cdpr::winch {
namespace {

class WinchPlannedFeedbackTest : public testing::Bench {
 protected:
  WinchPlannedFeedbackTest() { config_.feedback_use = FeedbackUse::kPlannedTension; }
};

TEST_F(WinchPlannedFeedbackTest, NuIsThePlansNotTheMeasuredCables) {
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

}  // namespace
}  // namespace cdpr::winch
