// Whole runs on the lumped-mass cables (sim/plant_cables.h): the short move completes on them, the summary
// (text and JSON) says which cables and which damping the plant used, and the quasi-static default says so too.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "sim/feedback_margin.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "sim_test_support.h"
#include "winch/config.h"

namespace cdpr::sim {
namespace {

Scenario DynamicShortMove() {
  Scenario s = test_support::LoadScenarioOrFail(std::string(CDPR_SIM_TEST_SCENARIO_DIR) + "/short-move.json");
  s.platform = PlatformModel::kDynamic;
  s.feedback = winch::FeedbackUse::kPlannedTension;
  return s;
}

double Figure(const DampingUsed& d, const std::string& name) {
  for (const auto& [n, v] : d.figures) {
    if (n == name) return v;
  }
  ADD_FAILURE() << "no damping figure " << name;
  return 0;
}

// Planned feedback: the move completes, the platform within 1 mm of the plan (0.53 mm max measured:
// the air drag is 0.1 N where the quasi-static plant's 2000 N s/m stand-in, unplanned, costs it 15.8 mm).
TEST(LumpedPlantRun, TheShortMoveCompletesAndTheSummaryNamesTheCablesAndTheDamping) {
  Scenario s = DynamicShortMove();
  s.plant_cables = PlantCables::kLumped;
  const Summary sum = test_support::RunInProcess(s, "inproc:lumped", 0);
  EXPECT_TRUE(sum.completed);
  EXPECT_LT(sum.tracking_max_mm, 1.0);
  EXPECT_EQ(sum.damping.plant_cables, "lumped");
  EXPECT_EQ(sum.damping.platform, "air");  // the default on lumped cables
  EXPECT_EQ(Figure(sum.damping, "cable_step_s"), 0.001);
  EXPECT_EQ(Figure(sum.damping, "cable_segments"), kLumpedSegments);
  EXPECT_EQ(Figure(sum.damping, "platform_drag_area_m2"), 1.0);  // cogiro.json
  EXPECT_GT(Figure(sum.damping, "cable_step_limit_s"), 0.001);
  const nlohmann::json j = nlohmann::json::parse(SummaryJson(sum));
  EXPECT_EQ(j.at("plant_cables"), "lumped");
  EXPECT_EQ(j.at("damping").at("platform"), "air");
  EXPECT_EQ(j.at("damping").at("cable_damping_ratio"), 0.01);
  EXPECT_NE(SummaryText(sum).find("damping: platform air, cables lumped ("), std::string::npos) << SummaryText(sum);
}

// The margin model takes the damping the plant has: none that is linear at rest on air drag (the default on
// lumped cables), the stand-in's 2000 N s/m and 2000 N m s on linear.
TEST(LumpedPlantRun, TheMarginModelTakesThePlantsDamping) {
  Scenario s = DynamicShortMove();
  const winch::WinchConfig config;
  EXPECT_EQ(LoopParametersOf(s, config).linear_damping_n_s_per_m, 2000.0);
  s.plant_cables = PlantCables::kLumped;
  EXPECT_EQ(LoopParametersOf(s, config).linear_damping_n_s_per_m, 0.0);
  EXPECT_EQ(LoopParametersOf(s, config).angular_damping_n_m_s, 0.0);
  s.platform_damping = PlatformDamping::kLinear;
  EXPECT_EQ(LoopParametersOf(s, config).angular_damping_n_m_s, 2000.0);
  s.plant_cables = PlantCables::kQuasiStatic;
  s.platform_damping = PlatformDamping::kAir;
  EXPECT_EQ(LoopParametersOf(s, config).linear_damping_n_s_per_m, 0.0);
}

// Measured feedback on lumped cables and air drag, the short move. The winches' defaults (direct share 0.35,
// no damping gain) rely on the stand-in's damping: the margin check refuses them (-0.056 at 1.80 Hz), and run
// anyway they let the platform's modes grow until a cable goes slack. Tuned for a platform without damping as
// the camera robot is (direct share 0, damping gain 6: docs/feedback_design.md section 2), the margin is
// 0.063 and the move completes within 1 mm of the plan (0.53 mm measured, as planned feedback on the same plant,
// the test above).
TEST(LumpedPlantRun, MeasuredFeedbackTunedForNoPlatformDampingCompletesTheShortMove) {
  Scenario s = DynamicShortMove();
  s.plant_cables = PlantCables::kLumped;
  s.feedback = winch::FeedbackUse::kMeasuredTension;
  Summary refused = test_support::RunInProcess(s, "inproc:lumped-refused", 2);
  ASSERT_TRUE(refused.feedback_damping_ratio.has_value());
  EXPECT_LT(*refused.feedback_damping_ratio, kMinFeedbackDampingRatio);
  EXPECT_NE(refused.error.find("least damping ratio at the start pose"), std::string::npos) << refused.error;
  s.allow_unstable_feedback = true;
  const Summary grew = test_support::RunInProcess(s, "inproc:lumped-unstable", 1);
  EXPECT_FALSE(grew.completed);

  s.allow_unstable_feedback = false;
  s.winch_parameters = {{"feedback_direct_share", 0.0}, {"feedback_damping_gain", 6.0}};
  const Summary sum = test_support::RunInProcess(s, "inproc:lumped-measured", 0);
  EXPECT_TRUE(sum.completed);
  ASSERT_TRUE(sum.feedback_damping_ratio.has_value());
  EXPECT_GE(*sum.feedback_damping_ratio, kMinFeedbackDampingRatio);
  EXPECT_LT(sum.tracking_max_mm, 1.0);
}

TEST(LumpedPlantRun, TheQuasiStaticDefaultReportsItsInventedDrag) {
  const Summary sum = test_support::RunInProcess(DynamicShortMove(), "inproc:lumped-default", 0);
  const nlohmann::json j = nlohmann::json::parse(SummaryJson(sum));
  EXPECT_EQ(j.at("plant_cables"), "quasi-static");
  EXPECT_EQ(j.at("damping").at("platform"), "linear");
  EXPECT_EQ(j.at("damping").at("linear_damping_n_s_per_m"), 2000.0);
  EXPECT_FALSE(j.at("damping").contains("cable_step_s"));
}

TEST(LumpedPlantRun, BadPlantCablesKeysAreRefusedByTheLoader) {
  Scenario s;
  std::string error;
  const std::string head = R"({"name": "t", "waypoints_com_m": [[0, 0, 1], [0.5, 0, 1]], )";
  EXPECT_FALSE(ParseScenario(head + R"("plant_cables": "lumpy"})", "t", &s, &error));
  EXPECT_NE(error.find("'plant_cables' = 'lumpy', expected quasi-static or lumped"), std::string::npos) << error;
  EXPECT_FALSE(ParseScenario(head + R"("platform_damping": "viscous"})", "t", &s, &error));
  EXPECT_NE(error.find("'platform_damping' = 'viscous', expected linear or air"), std::string::npos) << error;
  EXPECT_FALSE(ParseScenario(head + R"("plant_cables": "lumped", "platform": "quasi-static"})", "t", &s, &error));
  EXPECT_NE(error.find("'plant_cables' lumped needs 'platform' dynamic"), std::string::npos) << error;
  EXPECT_FALSE(ParseScenario(head + R"("plant_cable": "lumped"})", "t", &s, &error));
  EXPECT_NE(error.find("(did you mean 'plant_cables'?)"), std::string::npos) << error;
  EXPECT_FALSE(ParseScenario(head + R"("plant_cables": 1})", "t", &s, &error));
  EXPECT_NE(error.find("plant_cables"), std::string::npos) << error;
  ASSERT_TRUE(ParseScenario(head + R"("plant_cables": "lumped", "platform_damping": "linear"})", "t", &s, &error))
      << error;
  EXPECT_EQ(s.plant_cables, PlantCables::kLumped);
  EXPECT_EQ(s.platform_damping, PlatformDamping::kLinear);
}

}  // namespace
}  // namespace cdpr::sim
