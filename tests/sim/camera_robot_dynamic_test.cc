// The camera robot on the dynamic platform with no drag (camera-robot-dynamic.json): the 50 kg point mass on
// its four long cables has no damping but what the winches give it. The estimator's low-pass alone undamps its
// swing; its second low-pass (feedback_damping_gain) turns that into damping, as the margin model predicts and
// the simulator (exact catenaries, rigid body, the firmware) shows.
#include <gtest/gtest.h>

#include <string>

#include "sim/feedback_margin.h"
#include "sim_test_support.h"

namespace cdpr::sim {
namespace {

Scenario CameraRobotDynamic(winch::FeedbackUse feedback) {
  Scenario s = test_support::LoadBuiltInScenarioOrFail("camera-robot-dynamic");
  s.feedback = feedback;
  return s;
}

Summary RunCameraDynamic(const Scenario& s, int expected_rc) {
  return test_support::RunInProcess(s, "inproc:camera-dynamic", expected_rc);
}

TEST(CameraRobotDynamic, MeasuredFeedbackCompletesWithinPlannedFeedbacksErrorPlusTwoMillimetres) {
  // The target of docs/feedback_design.md for the camera robot with its 2 N tension noise.
  const Summary planned = RunCameraDynamic(CameraRobotDynamic(winch::FeedbackUse::kPlannedTension), 0);
  const Summary measured = RunCameraDynamic(CameraRobotDynamic(winch::FeedbackUse::kMeasuredTension), 0);
  ASSERT_TRUE(planned.completed);
  ASSERT_TRUE(measured.completed);
  EXPECT_TRUE(measured.faults.empty());
  EXPECT_TRUE(measured.warnings.empty());  // the noise's change per sample stays below the warning's 0.5 mm
  EXPECT_LE(measured.tracking_max_mm, planned.tracking_max_mm + 2.0);
  // Planned feedback leaves the swing the move excites undamped: still centimetres at the end of the 5 s hold.
  // Measured feedback damps it to well under a millimetre.
  EXPECT_GT(planned.final_dx_mm, 5.0);
  EXPECT_LT(measured.final_dx_mm, 1.0);
  for (int i = 0; i < measured.cable_count; ++i) {
    EXPECT_GE(measured.tension_min_n[static_cast<std::size_t>(i)], measured.tension_bound_min_n);
  }
  // The margin check at the start pose (docs/feedback_design.md: 0.058 at (25, 25, 5) m).
  EXPECT_GE(measured.feedback_damping_ratio.value(), kMinFeedbackDampingRatio);
}

TEST(CameraRobotDynamic, WithoutTheDampingGainTheMarginRefusesAndTheSimulatedSwingGrows) {
  // g = 0: the plain low-pass, whose integral action takes the swing's only damping. The margin model
  // predicts a least damping ratio of -0.16 at 0.5 Hz; cdpr_sim refuses, naming the parameters and the margin.
  Scenario s = CameraRobotDynamic(winch::FeedbackUse::kMeasuredTension);
  s.winch_parameters.emplace_back("feedback_damping_gain", 0.0);
  const Summary refused = RunCameraDynamic(s, 2);
  EXPECT_NE(refused.error.find("feedback_damping_gain 0"), std::string::npos) << refused.error;
  EXPECT_NE(refused.error.find("least damping ratio at the start pose is -0.16"), std::string::npos) << refused.error;
  // Run anyway, the simulator agrees: the swing grows until the cables leave their tension range, or until
  // the 18 Hz cable modes it drives ring so hard in the fed-back tensions that the coordinator's noise check
  // stops the run first (one gauge cannot tell a tension that swings that fast from noise).
  s.allow_unstable_feedback = true;
  const Summary grown = RunCameraDynamic(s, 1);
  EXPECT_FALSE(grown.completed);
  ASSERT_FALSE(grown.faults.empty());
  const FaultRecord& first = grown.faults.front();
  EXPECT_TRUE((first.code == "winch_fault" && first.winch_code == "tension_out_of_range") ||
              (first.code == "tension_noisy" && first.winch_code.empty()))
      << first.code << " " << first.winch_code;
}

TEST(CameraRobotDynamic, BlendFeedbackIsDampedToo) {
  const Summary planned = RunCameraDynamic(CameraRobotDynamic(winch::FeedbackUse::kPlannedTension), 0);
  const Summary blend = RunCameraDynamic(CameraRobotDynamic(winch::FeedbackUse::kBlend), 0);
  EXPECT_TRUE(blend.completed);
  EXPECT_LE(blend.tracking_max_mm, planned.tracking_max_mm + 2.0);
  EXPECT_LT(blend.final_dx_mm, 1.0);
}

}  // namespace
}  // namespace cdpr::sim
