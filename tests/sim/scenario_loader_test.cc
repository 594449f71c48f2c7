// The scenario loader: a file is read into ParseScenario (which the scenario_loader fuzzer drives), and every
// bad file gets false with a message naming the file and the key at fault, never an exception.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "sim/scenario.h"

namespace cdpr::sim {
namespace {

const std::string kShortMove = std::string(CDPR_SIM_TEST_SCENARIO_DIR) + "/short-move.json";

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(ScenarioLoader, ParsingTheFileTextGivesWhatLoadingTheFileGives) {
  Scenario loaded, parsed;
  std::string error;
  ASSERT_TRUE(LoadScenario(kShortMove, &loaded, &error)) << error;
  ASSERT_TRUE(ParseScenario(ReadFile(kShortMove), kShortMove, &parsed, &error)) << error;
  EXPECT_EQ(parsed.name, loaded.name);
  EXPECT_EQ(parsed.mass_kg, loaded.mass_kg);
  ASSERT_EQ(parsed.waypoints_com_m.size(), loaded.waypoints_com_m.size());
  for (std::size_t i = 0; i < parsed.waypoints_com_m.size(); ++i) {
    EXPECT_EQ(parsed.waypoints_com_m[i], loaded.waypoints_com_m[i]);
  }
  EXPECT_EQ(parsed.limits.velocity_max_m_per_s, loaded.limits.velocity_max_m_per_s);
}

TEST(ScenarioLoader, IssueElevensKeysAreReadAndCheckedAndDefaultToTheDynamicPlatform) {
  Scenario s;
  std::string error;
  ASSERT_TRUE(ParseScenario(R"({"name": "x", "waypoints_com_m": [[0, 0, 1]]})", "x.json", &s, &error)) << error;
  EXPECT_EQ(s.platform, PlatformModel::kDynamic);
  EXPECT_EQ(s.carried_mass_kg, 0.0);
  EXPECT_EQ(s.model_axial_stiffness_factor, 1.0);
  ASSERT_TRUE(ParseScenario(R"({"name": "x", "waypoints_com_m": [[0, 0, 1]], "platform": "quasi-static",
      "carried_mass_kg": 550, "model_axial_stiffness_factor": 0.9, "linear_damping_n_s_per_m": 0,
      "angular_damping_n_m_s": 10})",
                            "x.json", &s, &error))
      << error;
  EXPECT_EQ(s.platform, PlatformModel::kQuasiStatic);
  EXPECT_EQ(s.carried_mass_kg, 550.0);
  EXPECT_EQ(s.model_axial_stiffness_factor, 0.9);
  EXPECT_EQ(s.linear_damping_n_s_per_m, 0.0);
  EXPECT_EQ(s.angular_damping_n_m_s, 10.0);
  EXPECT_FALSE(
      ParseScenario(R"({"name": "x", "waypoints_com_m": [[0, 0, 1]], "platform": "rigid"})", "x.json", &s, &error));
  EXPECT_NE(error.find("'platform' = 'rigid'"), std::string::npos) << error;
  EXPECT_FALSE(
      ParseScenario(R"({"name": "x", "waypoints_com_m": [[0, 0, 1]], "carried_mass_kg": 0})", "x.json", &s, &error));
  EXPECT_NE(error.find("carried_mass_kg"), std::string::npos) << error;
  EXPECT_FALSE(ParseScenario(R"({"name": "x", "waypoints_com_m": [[0, 0, 1]], "model_axial_stiffness_factor": -1})",
                             "x.json", &s, &error));
  EXPECT_NE(error.find("model_axial_stiffness_factor"), std::string::npos) << error;
}

TEST(ScenarioLoader, BadFilesAreRefusedNamingTheFileAndTheKey) {
  Scenario s;
  s.name = "untouched";
  std::string error;
  EXPECT_FALSE(LoadScenario("/nonexistent/scenario.json", &s, &error));
  EXPECT_NE(error.find("/nonexistent/scenario.json"), std::string::npos) << error;
  EXPECT_FALSE(ParseScenario("{ not json", "broken.json", &s, &error));
  EXPECT_NE(error.find("broken.json"), std::string::npos) << error;
  EXPECT_FALSE(ParseScenario("5", "number.json", &s, &error));  // fuzz finding F7: threw out of the loader
  EXPECT_NE(error.find("number.json"), std::string::npos) << error;
  EXPECT_FALSE(ParseScenario(R"({"waypoints_com_m": [[0, 0, 1]], "mass_kg": -1})", "mass.json", &s, &error));
  EXPECT_NE(error.find("mass_kg"), std::string::npos) << error;
  EXPECT_FALSE(ParseScenario(R"({"waypoints_com_m": [[0, 0]]})", "points.json", &s, &error));
  EXPECT_NE(error.find("waypoints_com_m"), std::string::npos) << error;
  EXPECT_EQ(s.name, "untouched");
}

}  // namespace
}  // namespace cdpr::sim
