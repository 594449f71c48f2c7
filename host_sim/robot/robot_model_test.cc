#include "robot/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

namespace cdpr::robot {
namespace {

nlohmann::json ReadRaw(const std::string& file) {
  std::ifstream in(SharedDataPath(file));
  return nlohmann::json::parse(in);
}

TEST(RobotModel, LoadsCogiroAsInTheFile) {
  RobotModel m;
  std::string error;
  ASSERT_EQ(LoadRobotModel(SharedDataPath("cogiro.json"), &m, &error), Status::kOk) << error;
  const nlohmann::json raw = ReadRaw("cogiro.json");
  ASSERT_EQ(m.cable_count, static_cast<int>(raw["exit_points_A"].size()));
  EXPECT_FALSE(m.point_mass);
  EXPECT_EQ(m.dof(), 6);
  for (int i = 0; i < m.cable_count; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m.exit_point(i)(k), raw["exit_points_A"][i][k].get<double>());
      EXPECT_EQ(m.attachment_point(i)(k), raw["platform_attachment_points_B"][i][k].get<double>());
    }
  }
  const auto& inertia = raw["platform"]["inertia_at_com_products_convention"];
  EXPECT_EQ(m.platform.inertia_at_com_kg_m2(0, 0), inertia[0][0].get<double>());
  EXPECT_EQ(m.platform.inertia_at_com_kg_m2(0, 2), -inertia[0][2].get<double>());
  EXPECT_EQ(m.platform.inertia_at_com_kg_m2(2, 1), -inertia[2][1].get<double>());
  EXPECT_EQ(m.cable.axial_stiffness_n,
            raw["cable"]["young_modulus_E"].get<double>() * raw["cable"]["cross_section_A0"].get<double>());
  EXPECT_EQ(m.cable.weight_per_length_n_per_m, raw["cable"]["weight_per_length_w"].get<double>());
  EXPECT_NEAR(m.gravity_m_per_s2, 9.81, 1e-9);  // w / linear density in the file
  EXPECT_EQ(m.cable.tension_max_n, raw["cable"]["tension_max"].get<double>());
  EXPECT_TRUE(m.winch.present);
  EXPECT_EQ(m.winch.drum_radius_m, raw["winch"]["drum_radius"].get<double>());
}

TEST(RobotModel, LoadsCameraRobotAsPointMass) {
  RobotModel m;
  std::string error;
  ASSERT_EQ(LoadRobotModel(SharedDataPath("camera_robot.json"), &m, &error), Status::kOk) << error;
  const nlohmann::json raw = ReadRaw("camera_robot.json");
  EXPECT_EQ(m.cable_count, 4);
  EXPECT_TRUE(m.point_mass);
  EXPECT_EQ(m.dof(), 3);
  EXPECT_EQ(m.platform.mass_kg, raw["end_effector_mass"].get<double>());
  EXPECT_EQ(m.gravity_m_per_s2, raw["cable"]["gravity"].get<double>());
  EXPECT_NEAR(m.cable.weight_per_length_n_per_m, 0.188 * 9.8, 1e-12);
  EXPECT_TRUE(std::isinf(m.cable.axial_stiffness_n));
  EXPECT_EQ(m.cable.tension_min_n, raw["tension_min"].get<double>());
  EXPECT_FALSE(m.winch.present);
  EXPECT_EQ(m.exit_point(2)(1), raw["exit_points_A"][2][1].get<double>());
}

TEST(RobotModel, BadFilesNameTheProblem) {
  RobotModel m;
  std::string error;
  EXPECT_EQ(LoadRobotModel("/nonexistent/robot.json", &m, &error), Status::kFileNotReadable);
  EXPECT_NE(error.find("/nonexistent/robot.json"), std::string::npos);

  const std::string path = testing::TempDir() + "/bad_robot.json";
  {
    std::ofstream(path) << R"({"exit_points_A": [[0,0,1]], "end_effector_mass": -3,
                               "cable": {"linear_density": 1, "gravity": 9.8}, "tension_min": 1, "tension_max": 2})";
  }
  EXPECT_EQ(LoadRobotModel(path, &m, &error), Status::kBadValue);
  EXPECT_NE(error.find("end_effector_mass"), std::string::npos) << error;
  { std::ofstream(path) << R"({"exit_points_A": [[0,0,1]], "end_effector_mass": 3})"; }
  EXPECT_EQ(LoadRobotModel(path, &m, &error), Status::kMissingKey);
  EXPECT_NE(error.find("cable"), std::string::npos) << error;
  { std::ofstream(path) << "{ not json"; }
  EXPECT_EQ(LoadRobotModel(path, &m, &error), Status::kParseError);
  EXPECT_NE(error.find(path), std::string::npos) << error;
}

// The fuzzer drives ParseRobotModel; the file loader must be nothing more than reading the file into it.
TEST(RobotModel, ParsingTheFileTextGivesWhatLoadingTheFileGives) {
  const std::string path = SharedDataPath("cogiro.json");
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  RobotModel loaded, parsed;
  std::string error;
  ASSERT_EQ(LoadRobotModel(path, &loaded, &error), Status::kOk) << error;
  ASSERT_EQ(ParseRobotModel(text, "'cogiro text'", &parsed, &error), Status::kOk) << error;
  EXPECT_EQ(parsed.name, loaded.name);
  EXPECT_EQ(parsed.cable_count, loaded.cable_count);
  EXPECT_EQ(parsed.exit_points_m, loaded.exit_points_m);
  EXPECT_EQ(parsed.attachment_points_m, loaded.attachment_points_m);
  EXPECT_EQ(parsed.cable.axial_stiffness_n, loaded.cable.axial_stiffness_n);
  EXPECT_EQ(parsed.platform.mass_kg, loaded.platform.mass_kg);

  EXPECT_EQ(ParseRobotModel(text.substr(0, text.size() / 2), "'half of cogiro'", &parsed, &error), Status::kParseError);
  EXPECT_NE(error.find("'half of cogiro'"), std::string::npos) << error;
  EXPECT_EQ(parsed.name, loaded.name);  // untouched by the failure
}

// The floor z = 0 is the robot files' convention; a file whose frame is elsewhere turns it off, and a value
// that is not a boolean is refused.
TEST(RobotModel, TheFloorIsTheBaseFramesGroundUnlessTheFileSaysOtherwise) {
  const std::string path = SharedDataPath("cogiro.json");
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  RobotModel m;
  std::string error;
  ASSERT_EQ(ParseRobotModel(text, "'cogiro'", &m, &error), Status::kOk) << error;
  EXPECT_TRUE(m.base_frame_on_ground);
  ASSERT_EQ(LoadRobotModel(SharedDataPath("camera_robot.json"), &m, &error), Status::kOk) << error;
  EXPECT_TRUE(m.base_frame_on_ground);
  const std::size_t brace = text.find('{');
  ASSERT_NE(brace, std::string::npos);
  std::string off = text;
  off.insert(brace + 1, R"("base_frame_on_ground": false, )");
  ASSERT_EQ(ParseRobotModel(off, "'cogiro, frame elsewhere'", &m, &error), Status::kOk) << error;
  EXPECT_FALSE(m.base_frame_on_ground);
  std::string bad = text;
  bad.insert(brace + 1, R"("base_frame_on_ground": 0, )");
  EXPECT_EQ(ParseRobotModel(bad, "'cogiro, bad floor'", &m, &error), Status::kBadValue);
  EXPECT_NE(error.find("'base_frame_on_ground' is not true or false"), std::string::npos) << error;
}

// A calibrated robot file (docs/calibration.md) gives each cable's EA0 factor; a list of the wrong length or a
// factor that is not positive is refused naming it.
TEST(RobotModel, ACalibratedFileGivesEachCablesAxialStiffness) {
  std::ifstream in(SharedDataPath("cogiro.json"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t brace = text.find('{');
  ASSERT_NE(brace, std::string::npos);
  RobotModel m;
  std::string error;
  std::string calibrated = text;
  calibrated.insert(brace + 1, R"("cable_axial_stiffness_factor": [0.9, 1, 1, 1, 1, 1, 1, 1.1], )");
  ASSERT_EQ(ParseRobotModel(calibrated, "'calibrated'", &m, &error), Status::kOk) << error;
  EXPECT_DOUBLE_EQ(m.AxialStiffnessN(0), 0.9 * m.cable.axial_stiffness_n);
  EXPECT_DOUBLE_EQ(m.AxialStiffnessN(7), 1.1 * m.cable.axial_stiffness_n);
  std::string short_list = text;
  short_list.insert(brace + 1, R"("cable_axial_stiffness_factor": [1, 1], )");
  EXPECT_EQ(ParseRobotModel(short_list, "'short'", &m, &error), Status::kSizeMismatch);
  EXPECT_NE(error.find("one factor per cable (8)"), std::string::npos) << error;
  std::string zero = text;
  zero.insert(brace + 1, R"("cable_axial_stiffness_factor": [1, 1, 0, 1, 1, 1, 1, 1], )");
  EXPECT_EQ(ParseRobotModel(zero, "'zero'", &m, &error), Status::kBadValue);
  EXPECT_NE(error.find("'cable_axial_stiffness_factor'[2] = 0"), std::string::npos) << error;
}

// cogiro.json as text, and the same with a "calibration" object (`calibration`, JSON) as its first key.
std::string CogiroText() {
  std::ifstream in(SharedDataPath("cogiro.json"));
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string WithCalibration(std::string text, const std::string& calibration) {
  text.insert(text.find('{') + 1, R"("calibration": )" + calibration + ", ");
  return text;
}

// A calibrated file's encoder zeros and gauge calibrations (calibration/robot_file.h writes them): read per
// cable, 0 without them; a list of the wrong length, a value past its bound (the edges themselves taken) and an
// unknown key refused naming them.
TEST(RobotModel, ACalibratedFileGivesEachDrumsEncoderZeroAndEachGaugesCalibration) {
  const std::string text = CogiroText();
  auto with = [&](const std::string& calibration) { return WithCalibration(text, calibration); };
  RobotModel m;
  std::string error;
  ASSERT_EQ(ParseRobotModel(text, "'plain'", &m, &error), Status::kOk) << error;
  EXPECT_EQ(m.encoder_zero_m(3), 0.0);
  ASSERT_EQ(ParseRobotModel(with(R"({"method": "m", "note": "n", "encoder_zero_m": [0.001, 0, 0, -1, 0, 0, 0, 1]})"),
                            "'calibrated'", &m, &error),
            Status::kOk)
      << error;
  EXPECT_EQ(m.encoder_zero_m(0), 0.001);
  EXPECT_EQ(m.encoder_zero_m(3), -1.0);
  EXPECT_EQ(m.encoder_zero_m(7), 1.0);
  EXPECT_EQ(ParseRobotModel(with(R"({"encoder_zero_m": [0, 0]})"), "'short'", &m, &error), Status::kSizeMismatch);
  EXPECT_NE(error.find("one length per cable (8)"), std::string::npos) << error;
  EXPECT_EQ(ParseRobotModel(with(R"({"encoder_zero_m": [0, 0, 0, 0, 0, 1.0001, 0, 0]})"), "'far'", &m, &error),
            Status::kBadValue);
  EXPECT_NE(error.find("'calibration.encoder_zero_m'[5] = 1.0001 m must be a finite length within +-1 m"),
            std::string::npos)
      << error;
  ASSERT_EQ(ParseRobotModel(with(R"({"tension_offset_n": [1, 2, 3, 4, 5, 6, 7, -8], "tension_gain_error": [0.5, 0, 0, 0,
                                    0, 0, 0, -0.5], "slope_offset_rad": [0, 0, 0.002, 0, 0, 0, 0, 0]})"),
                            "'gauges'", &m, &error),
            Status::kOk)
      << error;
  EXPECT_EQ(m.tension_offset_n(7), -8.0);
  EXPECT_EQ(m.tension_gain_error(0), 0.5);
  EXPECT_EQ(m.slope_offset_rad(2), 0.002);
  EXPECT_EQ(ParseRobotModel(with(R"({"tension_gain_error": [0, 0, 0, 0.5001, 0, 0, 0, 0]})"), "'gain'", &m, &error),
            Status::kBadValue);
  EXPECT_NE(error.find("'calibration.tension_gain_error'[3] = 0.5001 must be a finite gain error within +-0.5"),
            std::string::npos)
      << error;
  EXPECT_EQ(ParseRobotModel(with(R"({"encoder_zeros": []})"), "'key'", &m, &error), Status::kBadValue);
  EXPECT_NE(error.find("unknown key 'calibration.encoder_zeros'"), std::string::npos) << error;
}

// The calibration's sigmas of the gauge quantities: -1 (not stated) without them; read per cable, 0 and the
// bound themselves taken; a negative sigma and one past its bound refused naming it.
TEST(RobotModel, ACalibratedFileMayStateHowWellItKnowsEachGauge) {
  const std::string text = CogiroText();
  auto with = [&](const std::string& calibration) { return WithCalibration(text, calibration); };
  RobotModel m;
  std::string error;
  ASSERT_EQ(ParseRobotModel(text, "'plain'", &m, &error), Status::kOk) << error;
  EXPECT_EQ(m.tension_offset_sigma_n(0), -1.0);
  EXPECT_EQ(m.tension_gain_sigma(7), -1.0);
  EXPECT_EQ(m.slope_offset_sigma_rad(4), -1.0);
  ASSERT_EQ(ParseRobotModel(with(R"({"tension_offset_sigma_n": [0.1, 0, 0, 0, 0, 0, 0, 1e6], "tension_gain_sigma":
                                    [0.001, 0, 0, 0, 0, 0, 0, 0.5], "slope_offset_sigma_rad": [0, 0, 0, 0, 0, 0, 0,
                                    2e-5]})"),
                            "'sigmas'", &m, &error),
            Status::kOk)
      << error;
  EXPECT_EQ(m.tension_offset_sigma_n(0), 0.1);
  EXPECT_EQ(m.tension_offset_sigma_n(7), 1e6);
  EXPECT_EQ(m.tension_gain_sigma(7), 0.5);
  EXPECT_EQ(m.slope_offset_sigma_rad(1), 0.0);
  EXPECT_EQ(m.slope_offset_sigma_rad(7), 2e-5);
  EXPECT_EQ(
      ParseRobotModel(with(R"({"tension_offset_sigma_n": [0, 0, -0.001, 0, 0, 0, 0, 0]})"), "'negative'", &m, &error),
      Status::kBadValue);
  EXPECT_NE(error.find("'calibration.tension_offset_sigma_n'[2] = -0.001 N must be a finite force in 0..1e6 N"),
            std::string::npos)
      << error;
  EXPECT_EQ(ParseRobotModel(with(R"({"tension_gain_sigma": [0, 0, 0, 0, 0, 0.5001, 0, 0]})"), "'far'", &m, &error),
            Status::kBadValue);
  EXPECT_NE(error.find("'calibration.tension_gain_sigma'[5] = 0.5001 must be a finite gain error in 0..0.5"),
            std::string::npos)
      << error;
}

// The optional "damping" object: the files' values, the defaults without it, and bad keys and values refused
// at their edges, each named.
TEST(RobotModel, DampingKeysAreReadWithDefaultsAndBadOnesRefused) {
  RobotModel m;
  std::string error;
  ASSERT_EQ(LoadRobotModel(SharedDataPath("cogiro.json"), &m, &error), Status::kOk) << error;
  EXPECT_EQ(m.damping.cable_diameter_m, 0.004);  // cable.diameter
  EXPECT_EQ(m.damping.platform_drag_area_m2, 1.0);
  const std::string body = R"("exit_points_A": [[0,0,1]], "end_effector_mass": 3, "tension_min": 1, "tension_max": 2,
                               "cable": {"linear_density": 1, "gravity": 9.8})";
  auto parse = [&](const std::string& damping) {
    return ParseRobotModel("{" + body + damping + "}", "'t'", &m, &error);
  };
  ASSERT_EQ(parse(""), Status::kOk) << error;
  EXPECT_EQ(m.damping.cable_diameter_m, 0.0);  // no drag on the cables
  EXPECT_EQ(m.damping.cable_damping_ratio, 0.01);
  EXPECT_EQ(m.damping.platform_drag_area_m2, 0.0);
  EXPECT_EQ(parse(R"(, "damping": {"cable_damping_ratio": 1})"), Status::kOk) << error;  // the upper edge
  EXPECT_EQ(parse(R"(, "damping": {"platform_drag_area": 0})"), Status::kOk) << error;   // zero: no drag
  EXPECT_EQ(parse(R"(, "damping": {"cable_damping_ratio": 1.0000001})"), Status::kBadValue);
  EXPECT_NE(error.find("'damping.cable_damping_ratio' = 1.000000 must be in [0, 1"), std::string::npos) << error;
  EXPECT_EQ(parse(R"(, "damping": {"air_density": -0.1})"), Status::kBadValue);
  EXPECT_NE(error.find("damping.air_density"), std::string::npos) << error;
  EXPECT_EQ(parse(R"(, "damping": {"cable_damping_frequency_hz": 0})"), Status::kBadValue);
  EXPECT_NE(error.find("must be in (0, "), std::string::npos) << error;
  EXPECT_EQ(parse(R"(, "damping": {"platform_area": 1})"), Status::kBadValue);
  EXPECT_NE(error.find("unknown key 'damping.platform_area'"), std::string::npos) << error;
  EXPECT_EQ(parse(R"(, "damping": 3)"), Status::kBadValue);
  EXPECT_NE(error.find("'damping' is not an object"), std::string::npos) << error;
}

}  // namespace
}  // namespace cdpr::robot
