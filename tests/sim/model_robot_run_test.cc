// A model robot file (scenario "model_robot", cdpr_sim --model-robot): the coordinator and the winches run on
// it while the plant stays the scenario's robot and its truth. With the truth's own EA0 per cable and encoder
// zeros as the model, the rest error they made is gone; the set-up refuses what a model cannot drive.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "calibration/robot_file.h"
#include "robot/robot_model.h"
#include "sim/run_setup.h"
#include "sim/scenario.h"
#include "sim/simulation.h"
#include "sim/tolerance_envelope.h"
#include "sim_test_support.h"

namespace cdpr::sim {
namespace {

constexpr std::uint64_t kSample = 3;  // EA0 factors 0.75-1.29 over the cables, zeros -0.9..+1.8 mm

Scenario EnvelopeRun() {
  Scenario s = test_support::LoadBuiltInScenarioOrFail("feedback-main");
  s.tolerances_file = std::string(CDPR_SIM_TEST_DATA_DIR) + "/ea0-and-zeros-tolerances.json";
  s.tolerance_seed = kSample;
  s.stiffness_calibration.duration_s = 0;  // one EA0 for all cables: the model gives each its own
  return s;
}

// cogiro.json with `factors` and `zeros` (its own exit points), written as a self-calibration writes its
// corrected file (calibration/robot_file.h).
// The robot file's own values as a calibration (its exit points, EA0 factors 1, zeros 0, gauges as they read).
calibration::CalibrationParameters FileAsCalibration(int cables) {
  robot::RobotModel file;
  std::string error;
  EXPECT_EQ(robot::LoadRobotModel(robot::SharedDataPath("cogiro.json"), &file, &error), robot::Status::kOk) << error;
  calibration::CalibrationParameters p;
  p.cable_count = cables;
  for (int i = 0; i < cables; ++i) p.cable[static_cast<std::size_t>(i)].exit_point_m = file.exit_point(i);
  return p;
}

std::string WriteModel(const std::string& name, const calibration::CalibrationParameters& p) {
  std::string path = ::testing::TempDir() + name;
  std::string error;
  EXPECT_TRUE(calibration::WriteCalibratedRobotFile(robot::SharedDataPath("cogiro.json"), path, p, &error)) << error;
  return path;
}

std::string WriteModel(const std::string& name, const std::array<double, kMaxWinches>& factors,
                       const std::array<double, kMaxWinches>& zeros, int cables) {
  calibration::CalibrationParameters p = FileAsCalibration(cables);
  for (std::size_t k = 0; k < static_cast<std::size_t>(cables); ++k) {
    p.cable[k].axial_stiffness_factor = factors[k];
    p.cable[k].encoder_zero_m = zeros[k];
  }
  return WriteModel(name, p);
}

TEST(ModelRobot, TheTruthsStiffnessAndZerosAsTheModelTakeOutTheRestErrorTheyMade) {
  Scenario s = EnvelopeRun();
  ToleranceEnvelope envelope;
  std::string error;
  ASSERT_TRUE(LoadToleranceEnvelope(s.tolerances_file, &envelope, &error)) << error;
  const ToleranceSample truth = DrawToleranceSample(envelope, s.sensors, 8, kSample);
  std::array<double, kMaxWinches> zeros{};
  for (std::size_t k = 0; k < 8; ++k) zeros[k] = truth.sensors[k].encoder_zero_error_m;

  const Summary nominal = test_support::RunInProcess(s, "inproc:model-robot-nominal", 0);
  ASSERT_TRUE(nominal.final_dx_mm > 0) << SummaryText(nominal);
  // The stretch error of the wrong EA0s: T L / EA0 (1 - 1 / f), several mm on 10-15 m cables at 1-3 kN.
  EXPECT_GT(nominal.final_dx_mm, 5.0) << SummaryText(nominal);

  s.model_robot_file = WriteModel("model-truth.json", truth.axial_stiffness_factor, zeros, 8);
  const Summary modelled = test_support::RunInProcess(s, "inproc:model-robot-truth", 0);
  EXPECT_EQ(modelled.model_robot, s.model_robot_file);
  // Nothing else is off and nothing is noisy: what stays is the loop's own residual at rest (0.02 mm). A zero
  // taken with the wrong sign would leave twice the zeros' millimetres.
  EXPECT_LT(modelled.final_dx_mm, 0.1) << SummaryText(modelled);

  // Each half alone leaves its own part: the zeros' millimetres, or the EA0s'.
  std::array<double, kMaxWinches> ones{};
  ones.fill(1.0);
  s.model_robot_file = WriteModel("model-zeros.json", ones, zeros, 8);
  const Summary zeros_only = test_support::RunInProcess(s, "inproc:model-robot-zeros", 0);
  EXPECT_GT(zeros_only.final_dx_mm, 2.0) << SummaryText(zeros_only);
}

// The gauges' offsets and gains alone (the robot file's EA0 and zeros): measured feedback drives each gauge's
// reading to the plan, so the cable carries the gauge's error (0.4 mm at rest on sample 3); with the truth's
// calibration in the model each winch takes its readings back (winch/sensor_front_end.h) and it is gone.
TEST(ModelRobot, TheTruthsGaugeCalibrationAsTheModelTakesOutTheRestErrorOfTheGauges) {
  Scenario s = EnvelopeRun();
  s.tolerances_file = std::string(CDPR_SIM_TEST_DATA_DIR) + "/gauge-tolerances.json";
  ToleranceEnvelope envelope;
  std::string error;
  ASSERT_TRUE(LoadToleranceEnvelope(s.tolerances_file, &envelope, &error)) << error;
  const ToleranceSample truth = DrawToleranceSample(envelope, s.sensors, 8, kSample);
  const Summary nominal = test_support::RunInProcess(s, "inproc:model-robot-gauges-nominal", 0);
  EXPECT_GT(nominal.final_dx_mm, 0.2) << SummaryText(nominal);

  calibration::CalibrationParameters p = FileAsCalibration(8);
  for (std::size_t k = 0; k < 8; ++k) {
    p.cable[k].tension_offset_n = truth.sensors[k].tension.offset;
    p.cable[k].tension_gain_error = truth.sensors[k].tension.gain_error;
    p.cable[k].slope_offset_rad = truth.sensors[k].slope.offset;
  }
  s.model_robot_file = WriteModel("model-gauges.json", p);
  const Summary modelled = test_support::RunInProcess(s, "inproc:model-robot-gauges", 0);
  // What stays is the loop's own residual at rest, noise-free (0.012 mm).
  EXPECT_LT(modelled.final_dx_mm, 0.05) << SummaryText(modelled);
}

// A calibration's sigmas go into its file for what the fit solved (here the offsets and gains, not the slopes:
// sigma 0 on every cable), and the gauges' cross-check then tolerates 5 sigma of the largest instead of the
// envelope's widest error where that is less: the offsets' 5 x 0.2 N, not 30 N; the gains' envelope 1 %, less
// than 5 x 0.3 %; the slopes' envelope, not stated. Without a model's sigmas, the envelope's.
TEST(ModelRobot, TheGaugesCrossCheckToleratesWhatTheCalibrationLeaves) {
  calibration::CalibrationParameters p = FileAsCalibration(8);
  calibration::Identifiability sigmas;
  for (std::size_t k = 0; k < 8; ++k) {
    sigmas.tension_offset_sigma_n[k] = 0.1 + 0.0125 * static_cast<double>(k);  // largest 0.1875 N, cable 8
    sigmas.tension_gain_sigma[k] = k == 2 ? 0.003 : 0.001;
  }
  const std::string path = ::testing::TempDir() + "model-sigmas.json";
  std::string error;
  ASSERT_TRUE(calibration::WriteCalibratedRobotFile(robot::SharedDataPath("cogiro.json"), path, p, &error, &sigmas))
      << error;
  robot::RobotModel model;
  ASSERT_EQ(robot::LoadRobotModel(path, &model, &error), robot::Status::kOk) << error;
  EXPECT_EQ(model.tension_offset_sigma_n(7), 0.1875);
  EXPECT_EQ(model.tension_gain_sigma(2), 0.003);
  EXPECT_EQ(model.slope_offset_sigma_rad(0), -1.0);  // not solved: not written, not stated

  const Scenario s = EnvelopeRun();
  ToleranceEnvelope envelope;
  ASSERT_TRUE(LoadToleranceEnvelope(robot::SharedDataPath("cogiro_tolerances.json"), &envelope, &error)) << error;
  const coordinator::GaugeResidualConfig calibrated = GaugeResidualConfigOf(s, &envelope, model);
  EXPECT_DOUBLE_EQ(calibrated.tolerated_offset_n, kCalibratedGaugeSigmas * 0.1875);
  EXPECT_DOUBLE_EQ(calibrated.tolerated_gain, 0.01);
  EXPECT_DOUBLE_EQ(calibrated.tolerated_slope_offset_rad, 0.002);
  // At the edge: 5 sigma just under the envelope's 1 % is taken.
  model.tension_gain_sigma(2) = 0.00199;
  EXPECT_DOUBLE_EQ(GaugeResidualConfigOf(s, &envelope, model).tolerated_gain, kCalibratedGaugeSigmas * 0.00199);

  robot::RobotModel file;
  ASSERT_EQ(robot::LoadRobotModel(robot::SharedDataPath("cogiro.json"), &file, &error), robot::Status::kOk) << error;
  const coordinator::GaugeResidualConfig nominal = GaugeResidualConfigOf(s, &envelope, file);
  EXPECT_DOUBLE_EQ(nominal.tolerated_offset_n, 30.0);
  EXPECT_DOUBLE_EQ(nominal.tolerated_gain, 0.01);
  EXPECT_DOUBLE_EQ(nominal.tolerated_slope_offset_rad, 0.002);
}

TEST(ModelRobot, WhatAModelCannotDriveIsRefusedNamingIt) {
  Scenario s = EnvelopeRun();
  std::array<double, kMaxWinches> ones{}, zeros{};
  ones.fill(1.0);
  std::array<double, kMaxWinches> spread = ones;
  spread[2] = 1.1;
  RunOptions o;
  o.bus_uri = "inproc:model-robot-refusal";
  Summary sum;

  s.model_robot_file = WriteModel("model-spread.json", spread, zeros, 8);
  s.stiffness_calibration.duration_s = 2;
  EXPECT_EQ(RunSimulation(s, o, &sum), 2);
  EXPECT_NE(sum.error.find("gives each cable its own EA0, which 'stiffness_calibration'"), std::string::npos)
      << sum.error;
  // One EA0 for all (every factor 1): stiffness_calibration may fit it.
  s.model_robot_file = WriteModel("model-ones.json", ones, zeros, 8);
  robot::RobotModel model;
  std::string error;
  ASSERT_EQ(robot::LoadRobotModel(s.model_robot_file, &model, &error), robot::Status::kOk) << error;
  EXPECT_EQ(ModelRobotRefusal(s, model), "");
  model.axial_stiffness_factor(7) = 1.0001;
  EXPECT_NE(ModelRobotRefusal(s, model), "");

  s.stiffness_calibration.duration_s = 0;
  s.model_robot_file = "/nonexistent/model.json";
  EXPECT_EQ(RunSimulation(s, o, &sum), 2);
  EXPECT_EQ(sum.error.rfind("model_robot: ", 0), 0u) << sum.error;
  EXPECT_NE(sum.error.find("/nonexistent/model.json"), std::string::npos) << sum.error;

  // A model of another robot: the camera robot's 4 cables on a point mass (given the EA0 and drum it lacks).
  Scenario other = EnvelopeRun();
  other.axial_stiffness_n = 1e8;
  other.winch_robot_file = "cogiro.json";
  other.model_robot_file = "camera_robot.json";
  EXPECT_EQ(RunSimulation(other, o, &sum), 2);
  EXPECT_NE(sum.error.find("model_robot 'camera_robot.json' has 4 cables on a point mass, the robot 'cogiro.json' 8: "
                           "a model must be of the robot it drives"),
            std::string::npos)
      << sum.error;

  Scenario calibration = test_support::LoadBuiltInScenarioOrFail("cogiro-tolerance-calibration");
  calibration.model_robot_file = WriteModel("model-ones.json", ones, zeros, 8);
  EXPECT_EQ(RunSimulation(calibration, o, &sum), 2);
  EXPECT_NE(sum.error.find("with self_calibration: a self-calibration starts from the robot file it corrects"),
            std::string::npos)
      << sum.error;
}

}  // namespace
}  // namespace cdpr::sim
