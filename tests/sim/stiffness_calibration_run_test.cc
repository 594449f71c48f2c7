// The coordinator's EA0 calibration at rest in a whole run (coordinator/stiffness_calibration.h, scenario key
// "stiffness_calibration"): a model EA0 10 % low misplaces the platform by about a centimetre at rest; with
// the calibration the platform rests within 0.3 mm (docs/feedback_design.md's bound), and bad calibration settings are
// refused naming the key.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "sim/scenario.h"
#include "sim/simulation.h"
#include "sim_test_support.h"

namespace cdpr::sim {
namespace {

Scenario Calibration() {
  return test_support::LoadScenarioOrFail(std::string(CDPR_SIM_TEST_SCENARIO_DIR) + "/ea0-calibration.json");
}

Summary RunCalibrated(const Scenario& s, int expected_rc) {
  return test_support::RunInProcess(s, "inproc:calibration", expected_rc);
}

TEST(StiffnessCalibrationRun, AWrongEa0IsEstimatedAtRestAndThePlatformRestsWithinTheBound) {
  const Summary calibrated = RunCalibrated(Calibration(), 0);
  ASSERT_EQ(calibrated.stiffness_status, "ok") << calibrated.stiffness_message;
  // The model's EA0 is 0.9 of the plant's: the factor is 1 / 0.9, within 4 predicted sigmas (about 0.03 %).
  EXPECT_NEAR(calibrated.stiffness_factor, 1 / 0.9, 4 * calibrated.stiffness_factor_sigma);
  EXPECT_LT(calibrated.stiffness_factor_sigma, 1e-3);
  EXPECT_GT(calibrated.stiffness_samples, 400);  // 2 s of 250 Hz feedback
  EXPECT_TRUE(calibrated.completed);
  EXPECT_LE(calibrated.final_dx_mm, 0.3);
  // The estimate went to every winch's cable_axial_stiffness_n during the run.
  EXPECT_EQ(calibrated.stiffness_written.value(), 8);
  EXPECT_TRUE(calibrated.stiffness_write_refusals.empty());
  EXPECT_EQ(nlohmann::json::parse(SummaryJson(calibrated)).at("stiffness_written_to_winches"), 8);

  Scenario off = Calibration();
  off.stiffness_calibration.duration_s = 0;
  const Summary uncalibrated = RunCalibrated(off, 0);
  EXPECT_EQ(uncalibrated.stiffness_status, "");
  EXPECT_FALSE(uncalibrated.stiffness_written.has_value());
  EXPECT_GT(uncalibrated.final_dx_mm, 5.0);
}

// A model EA0 12.5 % low: the cables are 1.143 times stiffer than the winches believe, the loop gain of their
// correction is that much above 1, and without the null-space term's hold on it an internal force drifts until
// a cable goes slack. With the calibration (its estimate in the coordinator's plan and in every winch) and the
// null-space gain 0.5 the run completes and rests within the bound.
TEST(StiffnessCalibrationRun, AModelStiffnessTwelvePercentLowIsCalibratedAndTheRunCompletes) {
  Scenario s = Calibration();
  s.model_axial_stiffness_factor = 0.875;
  const Summary sum = RunCalibrated(s, 0);
  ASSERT_EQ(sum.stiffness_status, "ok") << sum.stiffness_message;
  EXPECT_NEAR(sum.stiffness_factor, 1 / 0.875, 4 * sum.stiffness_factor_sigma);
  EXPECT_EQ(sum.stiffness_written.value(), 8);
  EXPECT_TRUE(sum.completed);
  EXPECT_TRUE(sum.faults.empty());
  EXPECT_LE(sum.final_dx_mm, 0.3);
}

// The true factor is 1 / 0.9 = 1.111; a plausible range ending at 1.05 refuses the estimate. The run goes on
// with the model's wrong EA0: completed, no fault, but degraded (3), and the summary says so.
TEST(StiffnessCalibrationRun, ARefusedCalibrationIsADegradedRunNotACleanOne) {
  Scenario s = Calibration();
  s.stiffness_calibration.estimator.stiffness_factor_max = 1.05;
  const Summary sum = RunCalibrated(s, 3);
  EXPECT_TRUE(sum.completed);
  EXPECT_TRUE(sum.faults.empty());
  EXPECT_EQ(sum.stiffness_status, "out_of_range");
  EXPECT_EQ(sum.calibration_refused, "out_of_range: stiffness estimator: EA0 factor 1.111 outside [0.5, 1.05]");
  EXPECT_GT(sum.final_dx_mm, 5.0);
  const std::string text = SummaryText(sum);
  const std::size_t refused = text.find("calibration: REFUSED (" + sum.calibration_refused +
                                        "); the run went on with the configured EA0\nfaults: none\n");
  EXPECT_NE(refused, std::string::npos) << text;
  const nlohmann::json j = nlohmann::json::parse(SummaryJson(sum));
  EXPECT_EQ(j.at("calibration_refused"), sum.calibration_refused);
  nlohmann::json failure;
  failure["kind"] = "calibration_refused";
  failure["detail"] = sum.calibration_refused;
  EXPECT_EQ(j.at("failures"), nlohmann::json::array({failure}));
}

// Planned feedback uses no sensor, so a calibration would be skipped unseen: refused instead.
TEST(StiffnessCalibrationRun, PlannedFeedbackIsRefusedSinceItUsesNoSensor) {
  Scenario s = Calibration();
  s.feedback = winch::FeedbackUse::kPlannedTension;
  EXPECT_EQ(RunCalibrated(s, 2).error.rfind("'stiffness_calibration' needs measured or blend feedback", 0), 0u);
}

TEST(StiffnessCalibrationRun, ACalibrationLongerThanTheStartHoldIsRefused) {
  Scenario s = Calibration();
  s.start_hold_s = 2.4;  // duration 2 s + ramp 0.5 s do not fit
  const Summary sum = RunCalibrated(s, 2);
  EXPECT_NE(sum.error.find("start_hold_s"), std::string::npos) << sum.error;
}

TEST(StiffnessCalibrationRun, BadSettingsAreRefusedNamingTheKey) {
  const char* const base = R"({"name": "x", "waypoints_com_m": [[0, 0, 1]], "stiffness_calibration": )";
  struct Case {
    const char* json;
    const char* named;
  };
  for (const Case& c :
       {Case{R"({"duration_s": -1})", "duration_s"}, Case{R"({"ramp_s": 0})", "ramp_s"},
        Case{R"({"max_stiffness_sigma": 1})", "max_stiffness_sigma"},
        Case{R"({"tension_noise_n": 0})", "tension_noise_n"},
        Case{R"({"stiffness_factor_min": 1})", "stiffness_factor_min"}, Case{R"({"min_samples": 1.5})", "min_samples"},
        Case{R"({"bandwidth": 1})", "bandwidth"}, Case{R"(2)", "stiffness_calibration"}}) {
    Scenario s;
    std::string error;
    EXPECT_FALSE(ParseScenario(std::string(base) + c.json + "}", "x.json", &s, &error)) << c.json;
    EXPECT_NE(error.find(c.named), std::string::npos) << error;
  }
  Scenario s;
  std::string error;
  ASSERT_TRUE(ParseScenario(std::string(base) + R"({"duration_s": 1, "ramp_s": 0.25, "min_samples": 20})" + "}",
                            "x.json", &s, &error))
      << error;
  EXPECT_EQ(s.stiffness_calibration.duration_s, 1.0);
  EXPECT_EQ(s.stiffness_calibration.ramp_s, 0.25);
  EXPECT_EQ(s.stiffness_calibration.estimator.min_samples, 20);
  // The noise defaults to the sensors' with the feedback frame's steps.
  EXPECT_NEAR(s.stiffness_calibration.estimator.slope_noise_rad, 2.08e-4, 0.01e-4);
}

}  // namespace
}  // namespace cdpr::sim
