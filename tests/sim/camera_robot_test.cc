// The camera robot of papers/001 (4 cables, 3-DOF point mass, m = n + 1) in the whole lockstep simulation:
// its built-in scenario, and the refusal of a robot file the firmware cannot be configured for.
#include <gtest/gtest.h>

#include <string>

#include "sim_test_support.h"

namespace cdpr::sim {
namespace {

Scenario CameraRobot() { return test_support::LoadBuiltInScenarioOrFail("camera-robot"); }

Summary RunCamera(const Scenario& s, int expected_rc) {
  return test_support::RunInProcess(s, "inproc:camera", expected_rc);
}

TEST(CameraRobot, StraightLineOfPapers001RunsWithFourWinches) {
  const Summary sum = RunCamera(CameraRobot(), 0);
  EXPECT_TRUE(sum.completed);
  EXPECT_TRUE(sum.faults.empty());
  ASSERT_EQ(sum.cable_count, 4);
  EXPECT_EQ(sum.final_winch_states.size(), 4u);
  // papers/001: 50.5 m in 10 s; the smoothed trapezoid with its holds lasts 11.5 s + the 0.2 s run-out.
  EXPECT_GT(sum.simulated_s, 11.5);
  // At up to 6 m/s a drum lagging its reference by 2.5 control periods (1 ms each) is 15 mm behind.
  EXPECT_LT(sum.tracking_max_mm, 15.0);
  // At rest at the end only the model (31)'s error against the exact catenary is left: sub-millimetre.
  EXPECT_LT(sum.final_dx_mm, 1.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(sum.tension_min_n[static_cast<std::size_t>(i)], sum.tension_bound_min_n);
    EXPECT_LE(sum.tension_max_n[static_cast<std::size_t>(i)], sum.tension_bound_max_n);
  }
}

TEST(CameraRobot, MasslessLengthsMissTheEndByTheSag) {
  // A 100 m cable of w = 1.84 N/m under ~500 N is an arc about w^2 x^3 / (24 H^2) ~ 0.5 m longer than its
  // chord: lengths without the cable's weight (papers/001's "straight line model") put the platform
  // decimetres off, where the catenary models stay within a millimetre.
  Scenario s = CameraRobot();
  s.model = coordinator::LengthModel::kMassless;
  const Summary sum = RunCamera(s, 0);
  EXPECT_GT(sum.final_dx_mm, 50.0);
}

TEST(CameraRobot, MeasuredFeedbackThroughTheLowPassCompletesAndUnfilteredItLagsIntoATrackingFault) {
  // dL0/dtbx of a sagging 80-100 m cable is about -2 mm/N (d/dH of the arc length w^2 x^3 / (24 H^2)), so
  // 2 N of sensor noise is about 4 mm of target noise per 1 ms sample when the measured tension is used
  // unfiltered (feedback_direct_share 1): warned before the run, and the winches' saturated references lag
  // until the coordinator sees a drum off its command. The scenario's feedback_direct_share 0 leaves the
  // 0.2 Hz low-pass alone (stepped every 4 ms: alpha = 5.0e-3), whose white-noise gain
  // sqrt(alpha / (2 - alpha)) = 0.050 makes it 0.2 mm, and slow.
  Scenario s = CameraRobot();
  const Summary planned = RunCamera(s, 0);
  s.feedback = winch::FeedbackUse::kMeasuredTension;
  const Summary filtered = RunCamera(s, 0);
  EXPECT_TRUE(filtered.warnings.empty());
  EXPECT_TRUE(filtered.completed);
  // The target (docs/feedback_design.md): within planned feedback's error + 2 mm.
  EXPECT_LE(filtered.tracking_max_mm, planned.tracking_max_mm + 2.0);
  s.winch_parameters.emplace_back("feedback_direct_share", 1.0);
  const Summary sum = RunCamera(s, 1);
  ASSERT_EQ(sum.warnings.size(), 1u);
  EXPECT_NE(sum.warnings.front().find("tension-sensor noise"), std::string::npos) << sum.warnings.front();
  ASSERT_FALSE(sum.faults.empty());
  EXPECT_EQ(sum.faults.front().code, "tracking_error");
}

TEST(CameraRobot, InextensibleCablesWithoutAStiffnessAreRefusedNamingTheKey) {
  Scenario s = CameraRobot();
  s.axial_stiffness_n = 0;  // the robot file's cables are inextensible (EA0 = inf)
  const Summary sum = RunCamera(s, 2);
  EXPECT_NE(sum.error.find("axial_stiffness_n"), std::string::npos) << sum.error;
  s = CameraRobot();
  s.winch_robot_file.clear();  // the robot file has no drums
  EXPECT_NE(RunCamera(s, 2).error.find("winch_from_robot"), std::string::npos);
}

TEST(CameraRobot, UnknownOrPerWinchFirmwareParametersAreRefused) {
  Scenario s = CameraRobot();
  s.winch_parameters.emplace_back("drum_diameter_m", 0.1);
  EXPECT_NE(RunCamera(s, 2).error.find("drum_diameter_m"), std::string::npos);
  s = CameraRobot();
  s.winch_parameters.emplace_back("node_id", 2);
  EXPECT_NE(RunCamera(s, 2).error.find("node_id"), std::string::npos);
  s = CameraRobot();
  s.winch_parameters.emplace_back("tension_max_n", 20000);  // above the sensor's 10 kN: inconsistent
  EXPECT_NE(RunCamera(s, 2).error.find("tension_max_n"), std::string::npos);
}

}  // namespace
}  // namespace cdpr::sim
