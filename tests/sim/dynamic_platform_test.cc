// The dynamic platform (rigid body under the catenary forces) with the coordinator's feedback choices: the
// measured-tension configuration that oscillates into a slack cable is refused with its reason, the
// blend the firmware defaults to runs, and planning the inertial force m a helps planned feedback.
#include <string>

#include <gtest/gtest.h>

#include "sim/scenario.h"
#include "sim/simulation.h"

namespace cdpr::sim {
namespace {

Scenario DynamicShortMove(winch::FeedbackUse feedback) {
  Scenario s;
  std::string error;
  EXPECT_TRUE(LoadScenario(std::string(CDPR_SIM_TEST_SCENARIO_DIR) + "/short-move.json", &s, &error)) << error;
  s.platform = PlatformModel::kDynamic;
  s.feedback = feedback;
  return s;
}

Summary RunDynamic(const Scenario& s, int expected_rc) {
  RunOptions o;
  o.bus_uri = "inproc:dynamic";
  Summary sum;
  EXPECT_EQ(RunSimulation(s, o, &sum), expected_rc) << SummaryText(sum) << sum.error;
  return sum;
}

TEST(DynamicPlatform, FullMeasuredTensionFeedbackIsRefusedWithItsReason) {
  const Summary sum = RunDynamic(DynamicShortMove(winch::FeedbackUse::kMeasuredTension), 2);
  EXPECT_NE(sum.error.find("unstable"), std::string::npos) << sum.error;
  EXPECT_NE(sum.error.find("--feedback blend"), std::string::npos) << sum.error;
  EXPECT_EQ(sum.simulated_s, 0.0);  // refused before anything ran
  Scenario s = DynamicShortMove(winch::FeedbackUse::kBlend);
  s.winch_parameters.emplace_back("feedback_blend", 0.8);
  EXPECT_NE(RunDynamic(s, 2).error.find("measured share 0.80"), std::string::npos);
}

TEST(DynamicPlatform, FullMeasuredTensionFeedbackDoesGoSlackWhenRunAnyway) {
  // What the refusal prevents: the platform's oscillation grows until a cable's tension falls below
  // tension_min (100 N) and its winch holds on slack_cable, within about a second of the start.
  Scenario s = DynamicShortMove(winch::FeedbackUse::kMeasuredTension);
  s.allow_unstable_feedback = true;
  const Summary sum = RunDynamic(s, 1);
  EXPECT_FALSE(sum.completed);
  ASSERT_FALSE(sum.faults.empty());
  EXPECT_EQ(sum.faults.front().winch_code, "slack_cable");
  EXPECT_LT(sum.faults.front().time_s, 1.5);
}

TEST(DynamicPlatform, HalfMeasuredBlendRunsAndTracksBetterThanPlannedFeedback) {
  // The plant's drag (2000 N s/m: 1000 N at 0.5 m/s) is a load the coordinator does not plan; half of its
  // stretch is corrected by the blend, none by planned feedback.
  const Summary blend = RunDynamic(DynamicShortMove(winch::FeedbackUse::kBlend), 0);
  const Summary planned = RunDynamic(DynamicShortMove(winch::FeedbackUse::kPlannedTension), 0);
  EXPECT_TRUE(blend.completed);
  EXPECT_TRUE(blend.faults.empty());
  EXPECT_TRUE(planned.completed);
  EXPECT_LT(blend.tracking_max_mm, planned.tracking_max_mm);
  // 1000 N against the platform's ~1e5 N/m of cable stiffness is about 10 mm, plus the oscillation the
  // acceleration steps excite: a few centimetres at most.
  EXPECT_LT(planned.tracking_max_mm, 30.0);
  for (int i = 0; i < blend.cable_count; ++i) {
    EXPECT_GE(blend.tension_min_n[static_cast<std::size_t>(i)], blend.tension_bound_min_n);
  }
}

TEST(DynamicPlatform, PlanningTheInertialForceReducesTheTrackingError) {
  // 500 kg at 0.5 m/s^2 is 250 N that the static plan leaves to the cables' stretch.
  Scenario with = DynamicShortMove(winch::FeedbackUse::kPlannedTension);
  Scenario without = with;
  without.plan_inertial_force = false;
  EXPECT_LT(RunDynamic(with, 0).tracking_max_mm, RunDynamic(without, 0).tracking_max_mm);
}

}  // namespace
}  // namespace cdpr::sim
