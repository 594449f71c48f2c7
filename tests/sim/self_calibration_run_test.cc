// The self-calibration run over CAN (sim/self_calibration_run.h, scenario cogiro-self-calibration): on the
// committed seed it meets the issue's targets against the plant's truth, its parameters reach the winches and
// its corrected robot file loads; a short run takes the same path; too few poses are refused with the solver's
// reason and exit 3; the scenario key's bad values are refused naming them.
#include "sim/self_calibration_run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "calibration/pose_selection.h"
#include "robot/robot_model.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "sim_test_support.h"

namespace cdpr::sim {
namespace {

using nlohmann::json;

json RunAndSummarize(const Scenario& s, const std::string& out_dir, int expected_rc, Summary* sum) {
  RunOptions o;
  o.bus_uri = "inproc:self-calibration";
  o.out_dir = out_dir;
  EXPECT_EQ(RunSimulation(s, o, sum), expected_rc) << SummaryText(*sum) << sum->error;
  return json::parse(SummaryJson(*sum));
}

// A run of `s` into a fresh `out`, completed without faults, its calibration accepted from `poses` holds and
// verified at `held_out` poses: the summary's calibration object.
json RunAccepted(const Scenario& s, const std::string& out, int poses, int held_out) {
  std::filesystem::remove_all(out);
  Summary sum;
  const json j = RunAndSummarize(s, out, 0, &sum);
  EXPECT_TRUE(sum.completed);
  EXPECT_TRUE(j.at("faults").empty());
  const json& c = j.at("calibration");
  EXPECT_EQ(c.at("status"), "ok") << c.dump(1);
  EXPECT_EQ(c.at("poses"), poses);
  EXPECT_EQ(c.at("holds_used"), poses);
  EXPECT_EQ(c.at("held_out_poses"), held_out);
  return c;
}

// Each winch answered every write with the value asked now in force (a float on the bus): its length at zero
// count, its EA0 and, the scenario solving the gauges' offsets and gains, its gauges' calibration; the
// corrected robot file in `out` (the format of host_sim/data) holds what each winch took.
void ExpectEveryWinchTookTheCalibration(const json& c, const std::string& out) {
  EXPECT_EQ(c.at("parameters_written"), 40);
  EXPECT_TRUE(c.at("write_refusals").empty());
  ASSERT_EQ(c.at("winch_parameters").size(), 8u);
  robot::RobotModel calibrated;
  std::string error;
  ASSERT_EQ(robot::LoadRobotModel(out + "/calibrated_robot.json", &calibrated, &error), robot::Status::kOk) << error;
  ASSERT_EQ(calibrated.cable_count, 8);
  for (const json& w : c.at("winch_parameters")) {
    const int i = w.at("node").get<int>() - 1;
    for (const char* key : {"length_at_zero_count_m", "cable_axial_stiffness_n", "tension_offset_n", "slope_offset_rad",
                            "tension_gain_error"}) {
      EXPECT_EQ(w.at(key).at("in_force"), w.at(key).at("asked")) << "winch " << i + 1 << " " << key;
    }
    EXPECT_NEAR(w.at("tension_offset_n").at("in_force").get<double>(), calibrated.tension_offset_n(i), 1e-5);
    EXPECT_NEAR(w.at("tension_gain_error").at("in_force").get<double>(), calibrated.tension_gain_error(i), 1e-8);
    EXPECT_NEAR(w.at("slope_offset_rad").at("in_force").get<double>(), calibrated.slope_offset_rad(i), 1e-9);
    const double ea_n = w.at("cable_axial_stiffness_n").at("in_force").get<double>();
    EXPECT_NEAR(ea_n, calibrated.AxialStiffnessN(i), 1e-6 * ea_n) << "winch " << i + 1;  // float's 6e-8, rounded
  }
}

TEST(SelfCalibrationRun, CogiroMeetsTheTargetsOnTheCommittedSeedAndWritesTheWinches) {
  const std::string out = testing::TempDir() + "/self_calibration_run";
  const json c = RunAccepted(test_support::LoadBuiltInScenarioOrFail("cogiro-self-calibration"), out, 60, 20);
  ASSERT_EQ(c.at("status"), "ok");
  // 3.5 s of each 4 s hold at the 250 Hz exchange: 875 feedback frames from every winch.
  EXPECT_GE(c.at("feedback_samples_per_hold_min"), 870);
  // The noise model of the fit is the run's: chi-square per degree of freedom within +-0.2 of 1, which for
  // its 899 degrees of freedom (960 sensor residuals and 360 of the statics, 421 unknowns) is +-4.2 of its
  // standard deviations sqrt(2 / 899).
  EXPECT_NEAR(c.at("chi_square_per_dof").get<double>(), 1.0, 0.2);
  // The issue's targets, the largest error over the 8 cables against the plant's truth. The predicted
  // largest sigmas (0.21 mm, 0.080 mm, 0.088 %) put the targets 4.8, 2.5 and 11 sigmas away (seed 1's errors:
  // 0.40 mm, 0.12 mm, 0.10 %; held-out dX 0.17 mm); the held-out error's floor is the order-3 model's (0.02 mm
  // with the true parameters, docs/calibration.md).
  EXPECT_LE(c.at("exit_point_error_max_mm").get<double>(), 1.0);
  EXPECT_LE(c.at("encoder_zero_error_max_mm").get<double>(), 0.2);
  EXPECT_LE(c.at("axial_stiffness_error_max").get<double>(), 0.01);
  EXPECT_LE(c.at("verification_dX_max_mm_after").get<double>(), 0.5);
  // The gauges' gains (+-1 % in the plant) found from the platform's statics, within 3 of their largest
  // predicted sigma (seed 1: 0.083 % against 0.085 %); the mass the run carries is the one planned, and the
  // fit, which solves its factor, finds it within 3 sigmas (1.00074, sigma 0.00084).
  EXPECT_LE(c.at("tension_gain_error_max").get<double>(), 3 * c.at("tension_gain_sigma_max").get<double>());
  EXPECT_NEAR(c.at("carried_mass_factor").get<double>(), 1.0, 3 * c.at("carried_mass_factor_sigma").get<double>());
  // The plant's errors were there to find: before calibration the held-out poses are centimetres off.
  EXPECT_GE(c.at("verification_dX_max_mm_before").get<double>(), 5.0);
  // The straight-cable fit on the same data, beside it: it sees no slopes, so it is worse.
  EXPECT_EQ(c.at("straight_cable_status"), "ok");
  EXPECT_GT(c.at("straight_cable_verification_dX_max_mm").get<double>(),
            c.at("verification_dX_max_mm_after").get<double>());

  ExpectEveryWinchTookTheCalibration(c, out);
}

// The same path at a twentieth of the cost (tests/sim/scenarios/self-calibration-short.json): accepted, written,
// the second coordinator run to its end. The sanitizer step runs this one instead of the 60-pose run above.
TEST(SelfCalibrationRun, AShortCalibrationIsAcceptedAndEveryWinchTakesIt) {
  const std::string out = testing::TempDir() + "/self_calibration_short";
  const json c = RunAccepted(
      test_support::LoadScenarioOrFail(std::string(CDPR_SIM_TEST_SCENARIO_DIR) + "/self-calibration-short.json"), out,
      12, 2);
  ASSERT_EQ(c.at("status"), "ok");
  ExpectEveryWinchTookTheCalibration(c, out);
}

TEST(SelfCalibrationRun, TooFewPosesAreRefusedWithTheSolversReasonAndNothingIsWritten) {
  Summary sum;
  const json j = RunAndSummarize(test_support::LoadScenarioOrFail(std::string(CDPR_SIM_TEST_SCENARIO_DIR) +
                                                                  "/self-calibration-too-few-poses.json"),
                                 "", 3, &sum);
  const json& c = j.at("calibration");
  EXPECT_EQ(c.at("status"), "refused");
  EXPECT_EQ(c.at("solver_status"), "ill-posed");
  EXPECT_NE(c.at("message").get<std::string>().find("32 measurements for 64 unknowns"), std::string::npos)
      << c.at("message");
  EXPECT_NE(c.at("message").get<std::string>().find("hold at more poses"), std::string::npos);
  EXPECT_EQ(c.at("parameters_written"), 0);
  EXPECT_TRUE(c.at("exit_point_error_max_mm").is_null());
  EXPECT_TRUE(c.at("verification_dX_max_mm_after").is_null());
  EXPECT_NE(sum.calibration_refused.find("self_calibration: ill-posed"), std::string::npos) << sum.calibration_refused;
}

std::string Refusal(const std::string& self_calibration) {
  const std::string text =
      R"({"robot": "cogiro.json", "feedback": "planned", "self_calibration": )" + self_calibration + "}";
  Scenario s;
  std::string error;
  EXPECT_FALSE(ParseScenario(text, "t.json", &s, &error)) << self_calibration;
  return error;
}

// candidate_mass_factor_max: a candidate is kept only where the heaviest carried mass plans within the narrowed
// bounds too (the plan's tensions scale with a mass the run does not know yet), so fewer remain and every hold
// chosen is one the heavy platform can hold.
TEST(SelfCalibrationRun, TheHeaviestCarriedMassNarrowsTheCandidatesToThoseItCanHold) {
  Scenario s = test_support::LoadBuiltInScenarioOrFail("cogiro-tolerance-calibration");
  s.self_calibration.poses = 20;
  s.self_calibration.design_for_static_error = false;
  robot::RobotModel file;
  std::string error;
  ASSERT_EQ(robot::LoadRobotModel(robot::SharedDataPath("cogiro.json"), &file, &error), robot::Status::kOk) << error;
  auto prepared = [&](double factor, SelfCalibrationRun* run) {
    Scenario copy = s;
    copy.self_calibration.candidate_mass_factor_max = factor;
    EXPECT_TRUE(run->Prepare(&copy, file, robot::SharedDataPath("cogiro.json"), winch::WinchConfig{}, "", &error))
        << error;
  };
  SelfCalibrationRun planned, heavy;
  prepared(1.0, &planned);
  prepared(1.2, &heavy);
  EXPECT_LT(heavy.feasible_candidates(), planned.feasible_candidates());
  robot::MassProperties heaviest = file.platform;
  heaviest.mass_kg = 1.2 * s.mass_kg;
  const auto& c = s.self_calibration;
  const std::vector<robot::Pose> holdable =
      calibration::FeasibleCandidates(file, heaviest,
                                      {c.candidate_box_lo, c.candidate_box_hi, c.candidate_grid,
                                       c.candidate_tilt_deg * M_PI / 180, c.tension_margin_n});
  ASSERT_EQ(heavy.holds().size(), 20u);
  for (const CalibrationHold& h : heavy.holds()) {
    EXPECT_TRUE(std::any_of(holdable.begin(), holdable.end(), [&](const robot::Pose& p) {
      return p.position_m == h.commanded.position_m && p.rotation == h.commanded.rotation;
    })) << h.commanded.position_m.transpose();
  }
}

TEST(SelfCalibrationRun, BadValuesOfTheKeyAreRefusedNamingThem) {
  EXPECT_EQ(Refusal(R"({"hold_s": 2, "settle_s": 2})"),
            "scenario: self_calibration: settle_s = 2 s must be shorter than hold_s = 2 s (no part of the hold would "
            "be averaged)");
  EXPECT_NE(Refusal(R"({"candidate_grid": [9, 7]})").find("'candidate_grid' must be 3 whole numbers in [2, 100]"),
            std::string::npos);
  EXPECT_NE(Refusal(R"({"candidate_box_m": [1, 0, 0, 0, 1, 1]})").find("needs x0 < x1"), std::string::npos);
  EXPECT_NE(Refusal(R"({"poses": 2.5})").find("'poses' = 2.5 must be a whole number"), std::string::npos);
  EXPECT_NE(Refusal(R"({"poses": 0})").find("'poses' = 0 is outside [1, 10000]"), std::string::npos);
  EXPECT_NE(Refusal(R"({"hold_ss": 4})").find("unknown key 'hold_ss' (did you mean 'hold_s'?)"), std::string::npos);
  EXPECT_EQ(Refusal(R"({"design_for_static_error": "yes"})"),
            "scenario: self_calibration: 'design_for_static_error' must be true or false, not \"yes\"");
  EXPECT_EQ(Refusal(R"({"solve_gauge_gains": 1})"),
            "scenario: self_calibration: 'solve_gauge_gains' must be true or false, not 1");
  EXPECT_NE(Refusal(R"({"plant_gauge_offsets": {"tension_gain_max": 0.6}})")
                .find("plant_gauge_offsets: 'tension_gain_max' = 0.6 is outside [0, 0.5]"),
            std::string::npos);
  EXPECT_NE(
      Refusal(R"({"candidate_mass_factor_max": 0.999})").find("'candidate_mass_factor_max' = 0.999 is outside [1, 2]"),
      std::string::npos);
  EXPECT_NE(
      Refusal(R"({"candidate_mass_factor_max": 2.001})").find("'candidate_mass_factor_max' = 2.001 is outside [1, 2]"),
      std::string::npos);
  // Its poses are the path.
  Scenario s;
  std::string error;
  for (const double edge : {1.0, 2.0}) {
    EXPECT_TRUE(ParseScenario(R"({"self_calibration": {"candidate_mass_factor_max": )" + std::to_string(edge) + "}}",
                              "t.json", &s, &error))
        << error;
    EXPECT_EQ(s.self_calibration.candidate_mass_factor_max, edge);
  }
  EXPECT_FALSE(ParseScenario(R"({"waypoints_com_m": [[0, 0, 1]], "self_calibration": {}})", "t.json", &s, &error));
  EXPECT_NE(error.find("give no 'waypoints_com_m'"), std::string::npos) << error;
  EXPECT_TRUE(ParseScenario(R"({"self_calibration": {}})", "t.json", &s, &error)) << error;
  EXPECT_TRUE(s.self_calibration.enabled);
  EXPECT_EQ(s.self_calibration.poses, 60);
}

}  // namespace
}  // namespace cdpr::sim
