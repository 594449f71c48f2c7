#include "sim/plant_errors.h"

#include <gtest/gtest.h>

#include <cmath>

#include "robot/robot_model.h"
#include "sim/scenario.h"
#include "statics/forward_statics.h"

namespace cdpr::sim {
namespace {

robot::RobotModel Cogiro() {
  robot::RobotModel r;
  std::string error;
  EXPECT_EQ(robot::LoadRobotModel(robot::SharedDataPath("cogiro.json"), &r, &error), robot::Status::kOk) << error;
  return r;
}

TEST(PlantErrors, ExplicitErrorsMoveOnlyThePlantsCables) {
  std::string json = R"({"cables": [)";
  for (int i = 0; i < 8; ++i) {
    json += std::string(i ? "," : "") + R"({"exit_point_offset_m": [0.01, -0.02, 0.003], "encoder_zero_m": 0.004,)" +
            R"( "axial_stiffness_factor": 0.9, "weight_per_length_factor": 1.1})";
  }
  json += "]}";
  PlantErrors e;
  std::string error;
  ASSERT_TRUE(ParsePlantErrors(json, &e, &error)) << error;
  const robot::RobotModel file = Cogiro();
  robot::RobotModel plant = file;
  ASSERT_TRUE(ApplyPlantErrors(e, &plant, &error)) << error;
  for (int i = 0; i < 8; ++i) {
    EXPECT_DOUBLE_EQ(plant.exit_point(i).x(), file.exit_point(i).x() + 0.01);
    EXPECT_DOUBLE_EQ(plant.exit_point(i).y(), file.exit_point(i).y() - 0.02);
    EXPECT_DOUBLE_EQ(plant.exit_point(i).z(), file.exit_point(i).z() + 0.003);
    EXPECT_DOUBLE_EQ(plant.AxialStiffnessN(i), 0.9 * file.cable.axial_stiffness_n);
    EXPECT_DOUBLE_EQ(plant.WeightPerLengthNPerM(i), 1.1 * file.cable.weight_per_length_n_per_m);
  }
  // The encoder zero goes into the plant's per-winch sensor truth, the nominal sensors kept.
  bool per_winch = false;
  std::array<WinchSensorTruth, kMaxWinches> sensors{};
  WinchSensorTruth nominal;
  nominal.tension.noise_stddev = 2.0;
  ApplyEncoderZeroErrors(e, 8, nominal, &per_winch, sensors.data());
  EXPECT_TRUE(per_winch);
  EXPECT_DOUBLE_EQ(sensors[3].encoder_zero_error_m, 0.004);
  EXPECT_DOUBLE_EQ(sensors[3].tension.noise_stddev, 2.0);
}

TEST(PlantErrors, ThePlantsStaticsCarryEachCablesOwnWeight) {
  // The vertical forces at the two ends of a catenary differ by the cable's weight, w_i L0_i: the plant's
  // statics must use the cable's own w.
  robot::RobotModel plant = Cogiro();
  plant.weight_per_length_factor(2) = 1.5;
  robot::CableVector lengths(8);
  const robot::Pose start = robot::PoseFromXyzEuler(robot::Vector3(0, 0, 2.0), robot::Vector3::Zero());
  robot::CableGeometries g;
  ASSERT_EQ(robot::InverseKinematics(plant, start, &g), robot::Status::kOk);
  for (int i = 0; i < 8; ++i) lengths(i) = g[i].chord_m - 0.002;
  statics::Equilibrium eq;
  std::string error;
  ASSERT_EQ(statics::SolveForwardStatics(plant, lengths, plant.platform, start, nullptr, &eq, &error),
            statics::Status::kOk)
      << error;
  for (int i : {1, 2}) {
    const auto& c = eq.cable[static_cast<std::size_t>(i)];
    const double weight_n = -(c.vertical_force_a_n + c.vertical_force_b_n);
    EXPECT_NEAR(weight_n, plant.WeightPerLengthNPerM(i) * lengths(i), 1e-9 * weight_n) << "cable " << i + 1;
  }
}

TEST(PlantErrors, DrawnErrorsFollowTheSeedAndSigmas) {
  PlantErrors a, b;
  std::string error;
  const std::string json = R"({"seed": 7, "exit_point_sigma_m": 0.01, "encoder_zero_sigma_m": 0.005,
                               "axial_stiffness_factor_range": [0.85, 1.15]})";
  ASSERT_TRUE(ParsePlantErrors(json, &a, &error)) << error;
  ASSERT_TRUE(ParsePlantErrors(json, &b, &error)) << error;
  EXPECT_EQ(a.source, "seed 7");
  double sum_sq = 0;
  for (int i = 0; i < 8; ++i) {
    const CableError& c = a.cable[static_cast<std::size_t>(i)];
    EXPECT_EQ(c.exit_point_offset_m, b.cable[static_cast<std::size_t>(i)].exit_point_offset_m);
    EXPECT_GE(c.axial_stiffness_factor, 0.85);
    EXPECT_LE(c.axial_stiffness_factor, 1.15);
    EXPECT_EQ(c.weight_per_length_factor, 1.0);  // no sigma given: no error
    sum_sq += c.exit_point_offset_m.squaredNorm();
  }
  // 24 Gaussian coordinates of sigma 10 mm: their RMS lies in [5, 15] mm with probability > 1 - 1e-6 (chi-square
  // with 24 degrees of freedom), so a wrong sigma or a zero draw fails.
  const double rms_m = std::sqrt(sum_sq / 24);
  EXPECT_GT(rms_m, 0.005);
  EXPECT_LT(rms_m, 0.015);
  PlantErrors other;
  ASSERT_TRUE(ParsePlantErrors(R"({"seed": 8, "exit_point_sigma_m": 0.01})", &other, &error)) << error;
  EXPECT_NE(other.cable[0].exit_point_offset_m, a.cable[0].exit_point_offset_m);
}

TEST(PlantErrors, BadInputIsRefusedNamingTheValue) {
  PlantErrors e;
  std::string error;
  EXPECT_FALSE(ParsePlantErrors(R"({"seed": 1, "exit_point_sigma_m": 0.5})", &e, &error));
  EXPECT_NE(error.find("'exit_point_sigma_m' = 0.5"), std::string::npos) << error;
  EXPECT_FALSE(ParsePlantErrors(R"({"cables": [{"exit_point_offset_m": [0, 2, 0]}]})", &e, &error));
  EXPECT_NE(error.find("cable 1: 'exit_point_offset_m'[1] = 2"), std::string::npos) << error;
  EXPECT_FALSE(ParsePlantErrors(R"({"cables": [{"axial_stiffness_factor": 0}]})", &e, &error));
  EXPECT_NE(error.find("'axial_stiffness_factor' = 0"), std::string::npos) << error;
  EXPECT_FALSE(ParsePlantErrors(R"({"seed": 1, "cables": []})", &e, &error));
  EXPECT_NE(error.find("not both"), std::string::npos) << error;
  EXPECT_FALSE(ParsePlantErrors(R"({"sed": 1})", &e, &error));
  EXPECT_NE(error.find("'sed' (did you mean 'seed'?)"), std::string::npos) << error;
  EXPECT_FALSE(ParsePlantErrors(R"({"seed": 1, "axial_stiffness_factor_range": [1.2, 0.9]})", &e, &error));
  EXPECT_NE(error.find("[1.2,0.9]"), std::string::npos) << error;
  // Explicit errors for 2 cables on an 8-cable robot.
  ASSERT_TRUE(ParsePlantErrors(R"({"cables": [{}, {}]})", &e, &error)) << error;
  robot::RobotModel plant = Cogiro();
  EXPECT_FALSE(ApplyPlantErrors(e, &plant, &error));
  EXPECT_NE(error.find("2 cables given, the robot 'CoGiRo' has 8"), std::string::npos) << error;
}

TEST(PlantErrors, TheScenarioKeyReachesTheScenario) {
  Scenario s;
  std::string error;
  ASSERT_TRUE(ParseScenario(
      R"({"waypoints_com_m": [[0, 0, 1], [0.1, 0, 1]], "plant_errors": {"seed": 3, "encoder_zero_sigma_m": 0.005}})",
      "test", &s, &error))
      << error;
  EXPECT_TRUE(s.plant_errors.given);
  EXPECT_NE(s.plant_errors.cable[0].encoder_zero_error_m, 0.0);
  EXPECT_FALSE(
      ParseScenario(R"({"waypoints_com_m": [[0, 0, 1], [0.1, 0, 1]], "plant_errors": 3})", "test", &s, &error));
  EXPECT_NE(error.find("'plant_errors' must be an object"), std::string::npos) << error;
}

}  // namespace
}  // namespace cdpr::sim
