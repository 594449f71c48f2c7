// The scenario loader: a file is read into ParseScenario (which the scenario_loader fuzzer drives), and every
// bad file gets false with a message naming the file and the key at fault, never an exception.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "coordinator/trajectory.h"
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

TEST(ScenarioLoader, TheFeedbackKeysAreReadAndCheckedAndDefaultToTheDynamicPlatform) {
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

// Parses `json` as "x.json" and returns the loader's message ("" when it loads).
std::string ErrorOf(const std::string& json) {
  Scenario s;
  std::string error;
  return ParseScenario(json, "x.json", &s, &error) ? std::string() : error;
}

const std::string kMove = R"("waypoints_com_m": [[0, 0, 1], [0.5, 0, 1]])";

TEST(ScenarioLoader, EveryBuiltInAndTestScenarioLoads) {
  const std::filesystem::path built_in = std::filesystem::path(BuiltInScenarioPath("cogiro-trajectory")).parent_path();
  int count = 0;
  for (const auto& dir : {built_in, std::filesystem::path(CDPR_SIM_TEST_SCENARIO_DIR)}) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() != ".json") continue;
      Scenario s;
      std::string error;
      EXPECT_TRUE(LoadScenario(entry.path().string(), &s, &error)) << entry.path() << ": " << error;
      ++count;
      // A self-calibration's path is made from the poses it chooses when the run is set up, which checks
      // that run's duration itself (tests/sim/self_calibration_run_test.cc runs both).
      if (s.self_calibration.enabled) continue;
      // And each fits in its max_duration_s (the set-up's CheckRunDuration).
      const double sweep_s = s.sweep_step_s * static_cast<double>(s.mass_sweep_kg.size());
      double duration_s = 0;
      if (s.poses.empty()) {
        coordinator::Trajectory t;
        ASSERT_TRUE(t.Build(s.waypoints_com_m, s.limits, s.dwell_s, s.start_hold_s, s.end_hold_s + sweep_s, &error))
            << entry.path() << ": " << error;
        duration_s = t.duration_s();
      } else {
        duration_s = s.start_hold_s + s.poses.back().time_s - s.poses.front().time_s + s.end_hold_s + sweep_s;
      }
      EXPECT_EQ(CheckRunDuration(s, duration_s), "") << entry.path();
    }
  }
  EXPECT_EQ(count, 20);  // 13 built-in, 7 test scenarios
}

TEST(ScenarioLoader, UnknownTopLevelKeysAreRefusedWithTheNearestKnownOne) {
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "carried_mass": 600})"),
            "scenario: unknown key 'carried_mass' (did you mean 'carried_mass_kg'?)");
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "mass": 600})"), "scenario: unknown key 'mass' (did you mean 'mass_kg'?)");
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "end_hlod_s": 2})"),
            "scenario: unknown key 'end_hlod_s' (did you mean 'end_hold_s'?)");
  // Far from every key: the known ones listed instead of a guess.
  const std::string far = ErrorOf("{" + kMove + R"(, "colour": "red"})");
  EXPECT_EQ(far.rfind("scenario: unknown key 'colour' (known: name, description, robot, ", 0), 0u) << far;
  // Refused before a path is looked for, so a misspelt path key is named as such.
  EXPECT_EQ(ErrorOf(R"({"waypoints_com": [[0, 0, 1]]})"),
            "scenario: unknown key 'waypoints_com' (did you mean 'waypoints_com_m'?)");
}

TEST(ScenarioLoader, SensorsMustBeAnObjectOfKnownKeys) {
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "sensors": {"tension_noise": 10}})"),
            "scenario: sensors: unknown key 'tension_noise' (did you mean 'tension_noise_n'?)");
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "sensors": 10})"), "scenario: 'sensors' must be an object");
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "sensors": {"tension_noise_n": 3, "slope_noise_rad": 0.001}})"), "");
}

TEST(ScenarioLoader, StiffnessCalibrationKeysGetTheSameSuggestion) {
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "stiffness_calibration": {"duration": 2}})"),
            "scenario: stiffness_calibration: unknown key 'duration' (did you mean 'duration_s'?)");
}

TEST(ScenarioLoader, DidYouMeanTakesSwapsAndUnitSuffixesAndNothingFar) {
  EXPECT_EQ(DidYouMean("mass_gk", {"mass_kg", "dwell_s"}), " (did you mean 'mass_kg'?)");
  EXPECT_EQ(DidYouMean("dwell", {"mass_kg", "dwell_s"}), " (did you mean 'dwell_s'?)");
  EXPECT_EQ(DidYouMean("speed", {"mass_kg", "dwell_s"}), " (known: mass_kg, dwell_s)");
  EXPECT_EQ(DidYouMean("speed", {}), "");
}

TEST(ScenarioLoader, TwoPathSourcesAreRefusedNamingBoth) {
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "trajectory_csv": "poses.csv"})"),
            "scenario: 'waypoints_com_m' and 'trajectory_csv' both give the path; give only one");
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "waypoints_from_robot": "table1_static_poses_com_m"})"),
            "scenario: 'waypoints_com_m' and 'waypoints_from_robot' both give the path; give only one");
  EXPECT_EQ(ErrorOf(R"({"waypoints_from_robot": "table1_static_poses_com_m", "trajectory_csv": "poses.csv"})"),
            "scenario: 'waypoints_from_robot' and 'trajectory_csv' both give the path; give only one");
}

TEST(ScenarioLoader, AStringKeyWithAnotherTypeIsRefusedNamingTheKey) {
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "name": 5})"), "scenario: 'name' must be a string, not number 5");
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "feedback": ["measured"]})"),
            "scenario: 'feedback' must be a string, not array [\"measured\"]");
  EXPECT_EQ(ErrorOf(R"({"trajectory_csv": null})"), "scenario: 'trajectory_csv' must be a string, not null");
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "name": "five"})"), "");
}

TEST(ScenarioLoader, StiffnessCalibrationWithPlannedFeedbackIsRefused) {
  const std::string calibration = R"(, "start_hold_s": 3, "stiffness_calibration": {"duration_s": 2})";
  EXPECT_EQ(ErrorOf("{" + kMove + calibration + R"(, "feedback": "planned"})"),
            "scenario: 'stiffness_calibration' needs measured or blend feedback: planned feedback uses no sensor, "
            "so it would calibrate nothing");
  EXPECT_EQ(ErrorOf("{" + kMove + calibration + R"(, "feedback": "blend"})"), "");
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "stiffness_calibration": {"duration_s": 0}, "feedback": "planned"})"), "");
}

TEST(ScenarioLoader, NumbersOutsideTheirRangeAreRefusedNamingKeyValueAndRange) {
  struct Case {
    const char* key;
    const char* at_bound;  // accepted
    const char* beyond;    // refused with `message`
    const char* message;
  };
  for (const Case& c : {
           Case{"linear_damping_n_s_per_m", "100000", "1e12",
                "'linear_damping_n_s_per_m' = 1e+12 is outside [0, 100000]"},
           Case{"linear_damping_n_s_per_m", "0", "-1", "'linear_damping_n_s_per_m' = -1 is outside [0, 100000]"},
           Case{"angular_damping_n_m_s", "100000", "100001", "'angular_damping_n_m_s' = 100001 is outside [0, 100000]"},
           Case{"internal_force_gain", "1", "1.000001", "'internal_force_gain' = 1.000001 is outside [0, 1]"},
           Case{"internal_force_gain", "0", "1e6", "'internal_force_gain' = 1000000 is outside [0, 1]"},
           Case{"mass_kg", "10000", "10000.5", "'mass_kg' = 10000.5 is outside (0, 10000]"},
           Case{"mass_kg", "1e-3", "0", "'mass_kg' = 0 is outside (0, 10000]"},
           Case{"axial_stiffness_n", "1e10", "1.1e10", "'axial_stiffness_n' = 1.1e+10 is outside (0, 1e+10]"},
           Case{"model_axial_stiffness_factor", "0.1", "0.09",
                "'model_axial_stiffness_factor' = 0.09 is outside [0.1, 10]"},
           Case{"velocity_max_m_per_s", "20", "20.1", "'velocity_max_m_per_s' = 20.1 is outside (0, 20]"},
           Case{"acceleration_max_m_per_s2", "100", "101", "'acceleration_max_m_per_s2' = 101 is outside (0, 100]"},
           Case{"smoothing_s", "10", "10.5", "'smoothing_s' = 10.5 is outside [0, 10]"},
           Case{"sweep_step_s", "0.1", "0.09", "'sweep_step_s' = 0.09 must be >= 0.1"},
           Case{"max_duration_s", "86400", "86401", "'max_duration_s' = 86401 is outside (0, 86400]"},
           Case{"end_hold_s", "0", "-0.5", "'end_hold_s' = -0.5 must be >= 0"},
       }) {
    EXPECT_EQ(ErrorOf("{" + kMove + ", \"" + c.key + "\": " + c.at_bound + "}"), "") << c.key << " " << c.at_bound;
    const std::string error = ErrorOf("{" + kMove + ", \"" + c.key + "\": " + c.beyond + "}");
    EXPECT_EQ(error.rfind(std::string("scenario: ") + c.message, 0), 0u) << c.key << ": " << error;
  }
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "sensors": {"slope_noise_rad": 0.2}})"),
            "scenario: sensors: 'slope_noise_rad' = 0.2 is outside [0, 0.1]");
  EXPECT_EQ(ErrorOf("{" + kMove + R"(, "mass_sweep_kg": {"a": 1}})"),
            "scenario: 'mass_sweep_kg' must be a list of masses");
}

}  // namespace
}  // namespace cdpr::sim
