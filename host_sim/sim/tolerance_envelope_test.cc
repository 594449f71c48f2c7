// The tolerance envelope: the shipped files load, a bad file is refused naming its key, a sample stays inside
// every range and is the same for the same seed, and applying it makes only the plant's truth and its events.
#include "sim/tolerance_envelope.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "robot/robot_model.h"

namespace cdpr::sim {
namespace {

ToleranceEnvelope Shipped(const std::string& file) {
  ToleranceEnvelope e;
  std::string error;
  EXPECT_TRUE(LoadToleranceEnvelope(robot::SharedDataPath(file), &e, &error)) << error;
  return e;
}

std::string Refusal(const std::string& text) {
  ToleranceEnvelope e;
  std::string error;
  EXPECT_FALSE(ParseToleranceEnvelope(text, "t.json", &e, &error)) << text;
  return error;
}

TEST(ToleranceEnvelope, TheShippedFilesHoldTheRangesTheyState) {
  const ToleranceEnvelope c = Shipped("cogiro_tolerances.json");
  EXPECT_EQ(c.axial_stiffness_factor.min, 0.75);
  EXPECT_EQ(c.axial_stiffness_factor.max, 1.30);
  EXPECT_EQ(c.mass_factor.min, 0.8);
  EXPECT_EQ(c.tension_noise_n.max, 10.0);
  EXPECT_EQ(c.tension_offset_n.min, -30.0);
  EXPECT_EQ(c.encoder_zero_m.max, 0.002);
  EXPECT_EQ(c.gauge_failure_kinds.size(), 3u);
  const ToleranceEnvelope k = Shipped("camera_robot_tolerances.json");
  EXPECT_EQ(k.mass_factor.min, 0.9);
  EXPECT_EQ(k.mass_factor.max, 1.1);
}

TEST(ToleranceEnvelope, EachRobotFileFindsItsEnvelopeBesideIt) {
  Scenario s;
  s.robot_file = "cogiro.json";
  EXPECT_EQ(ToleranceEnvelopePath(s), robot::SharedDataPath("cogiro_tolerances.json"));
  s.robot_file = "/nonexistent/robot.json";
  EXPECT_EQ(ToleranceEnvelopePath(s), "");
  s.tolerances_file = "camera_robot_tolerances.json";
  EXPECT_EQ(ToleranceEnvelopePath(s), robot::SharedDataPath("camera_robot_tolerances.json"));
  s.robot_file = "cogiro.json";
  s.tolerances_file = "none";
  EXPECT_EQ(ToleranceEnvelopePath(s), "");
}

TEST(ToleranceEnvelope, ABadFileIsRefusedNamingTheKey) {
  EXPECT_NE(Refusal(R"({"tension_nosie_n": {"min": 0, "max": 1, "source": "s"}})")
                .find("unknown key 'tension_nosie_n' (did you mean 'tension_noise_n'?)"),
            std::string::npos);
  EXPECT_NE(Refusal(R"({"tension_noise_n": {"min": 0, "max": 1}})").find("tension_noise_n: 'source' missing"),
            std::string::npos);
  EXPECT_NE(Refusal(R"({"tension_offset_n": {"min": 5, "max": -5, "source": "s"}})").find("min = 5 > max = -5"),
            std::string::npos);
  EXPECT_NE(Refusal(R"({"axial_stiffness_factor": {"min": 0.05, "max": 1, "source": "s"}})")
                .find("'min' = 0.05 is outside [0.1, 10]"),
            std::string::npos);
  EXPECT_NE(Refusal(R"({"gauge_failure": {"probability": 0.5, "source": "s"}})").find("with no 'kinds'"),
            std::string::npos);
  EXPECT_NE(Refusal(R"({"gauge_failure": {"probability": 0.5, "kinds": ["wobbly"], "source": "s"}})")
                .find("'wobbly' is not noisy, drift or stuck"),
            std::string::npos);
  EXPECT_NE(Refusal(R"({"winch_restart": {"probability": 1.5, "source": "s"}})").find("'probability' = 1.5"),
            std::string::npos);
  EXPECT_NE(Refusal(R"([1, 2])").find("not a JSON object"), std::string::npos);
  EXPECT_NE(Refusal(R"({"mass_factor": 1.1})").find("mass_factor: expected {"), std::string::npos);
}

TEST(ToleranceSample, EveryDrawIsInsideItsRangeAndTheSameForTheSameSeed) {
  const ToleranceEnvelope e = Shipped("cogiro_tolerances.json");
  const PlantSensorSpecs nominal;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const ToleranceSample s = DrawToleranceSample(e, nominal, 8, seed);
    EXPECT_GE(s.mass_factor, 0.8);
    EXPECT_LE(s.mass_factor, 1.2);
    for (std::size_t i = 0; i < 8; ++i) {
      EXPECT_GE(s.axial_stiffness_factor[i], 0.75);
      EXPECT_LE(s.axial_stiffness_factor[i], 1.30);
      EXPECT_GE(s.sensors[i].tension.noise_stddev, 0.0);
      EXPECT_LE(s.sensors[i].tension.noise_stddev, 10.0);
      EXPECT_LE(std::fabs(s.sensors[i].tension.offset), 30.0);
      EXPECT_LE(std::fabs(s.sensors[i].tension.gain_error), 0.01);
      EXPECT_LE(std::fabs(s.sensors[i].slope.offset), 0.002);
      EXPECT_LE(std::fabs(s.sensors[i].encoder_zero_error_m), 0.002);
      EXPECT_LE(s.sensors[i].tension.delay_ns, 1'000'000);
      EXPECT_EQ(s.sensors[i].tension.quantum, nominal.tension.quantum);  // the nominal resolution kept
    }
    if (s.restart_node > 0) {
      EXPECT_LE(s.restart_node, 8);
      EXPECT_GE(s.restart_down_s, 0.5);
      EXPECT_LE(s.restart_down_s, 3.0);
    }
    const ToleranceSample again = DrawToleranceSample(e, nominal, 8, seed);
    EXPECT_EQ(again.mass_factor, s.mass_factor);
    EXPECT_EQ(again.axial_stiffness_factor, s.axial_stiffness_factor);
    EXPECT_EQ(again.restart_node, s.restart_node);
  }
  EXPECT_NE(DrawToleranceSample(e, nominal, 8, 1).mass_factor, DrawToleranceSample(e, nominal, 8, 2).mass_factor);
}

TEST(ToleranceSample, EventsHappenAsOftenAsTheirProbabilitySays) {
  const ToleranceEnvelope e = Shipped("cogiro_tolerances.json");
  int restarts = 0, gauges = 0;
  const int n = 1000;
  for (int seed = 0; seed < n; ++seed) {
    const ToleranceSample s = DrawToleranceSample(e, PlantSensorSpecs{}, 8, static_cast<std::uint64_t>(seed));
    restarts += s.restart_node > 0;
    gauges += s.gauge_failure_node > 0;
  }
  // Binomial(1000, 0.2): mean 200, standard deviation 12.6; [150, 250] is 4 of them.
  EXPECT_GE(restarts, 150);
  EXPECT_LE(restarts, 250);
  EXPECT_GE(gauges, 150);
  EXPECT_LE(gauges, 250);
}

TEST(ToleranceSample, AKeyTheFileLeavesOutKeepsTheNominalValueAndOtherDrawsDoNotMove) {
  ToleranceEnvelope narrow, wide;
  std::string error;
  ASSERT_TRUE(ParseToleranceEnvelope(R"({"axial_stiffness_factor": {"min": 0.8, "max": 1.2, "source": "s"}})", "n",
                                     &narrow, &error))
      << error;
  ASSERT_TRUE(ParseToleranceEnvelope(R"({"axial_stiffness_factor": {"min": 0.8, "max": 1.2, "source": "s"},
                                         "tension_noise_n": {"min": 0, "max": 50, "source": "s"}})",
                                     "w", &wide, &error))
      << error;
  PlantSensorSpecs nominal;
  nominal.tension.noise_stddev = 2.0;
  const ToleranceSample a = DrawToleranceSample(narrow, nominal, 8, 7);
  const ToleranceSample b = DrawToleranceSample(wide, nominal, 8, 7);
  EXPECT_EQ(a.axial_stiffness_factor, b.axial_stiffness_factor);
  EXPECT_EQ(a.sensors[3].tension.noise_stddev, 2.0);
  EXPECT_NE(b.sensors[3].tension.noise_stddev, 2.0);
  EXPECT_EQ(a.mass_factor, 1.0);
  EXPECT_EQ(a.restart_node, 0);
  EXPECT_EQ(a.gauge_failure_node, 0);
}

// A sample with both events: winch 4 restarts half-way, gauge 2 drifts from a quarter of the motion.
ToleranceSample EventfulSample() {
  ToleranceSample s;
  s.seed = 3;
  s.cable_count = 8;
  s.mass_factor = 1.1;
  s.axial_stiffness_factor.fill(1.2);
  s.restart_node = 4;
  s.restart_at_fraction = 0.5;
  s.restart_down_s = 1.23456;
  s.gauge_failure_node = 2;
  s.gauge_failure_kind = SensorFailure::kDrifting;
  s.gauge_failure_at_fraction = 0.25;
  s.gauge_drift_n_per_s = -4;
  return s;
}

TEST(ToleranceSample, ApplyingItSetsThePlantsTruthAndItsEventsOnControlTicks) {
  const ToleranceSample s = EventfulSample();
  Scenario scenario;
  scenario.mass_kg = 500;
  std::string error;
  ASSERT_TRUE(ApplyToleranceSample(s, 1.0, 11.0, &scenario, &error)) << error;
  EXPECT_NEAR(scenario.carried_mass_kg, 550.0, 1e-12);
  EXPECT_EQ(scenario.mass_kg, 500.0);  // the coordinator's plan is unchanged
  EXPECT_EQ(scenario.plant_axial_stiffness_factor[7], 1.2);
  EXPECT_TRUE(scenario.per_winch_sensors);
  EXPECT_EQ(scenario.faults.kill_node, 4);
  EXPECT_EQ(scenario.faults.kill_at_ns, 6'000'000'000);        // 1 + 0.5 x 10 s
  EXPECT_EQ(scenario.faults.restart_after_ns, 1'235'000'000);  // 1.23456 s to the 1 ms tick
  ASSERT_EQ(scenario.faults.sensors.size(), 1u);
  EXPECT_EQ(scenario.faults.sensors[0].node, 2);
  EXPECT_EQ(scenario.faults.sensors[0].failure.kind, SensorFailure::kDrifting);
  EXPECT_EQ(scenario.faults.sensors[0].failure.from_ns, 3'500'000'000);
  EXPECT_EQ(scenario.faults.sensors[0].failure.drift_per_s, -4.0);
}

// "tolerance_events": false takes the sample's truth without its restart and gauge failure (a scenario's own
// kill is then no conflict), and its JSON says the events were drawn but not injected.
TEST(ToleranceSample, WithoutItsEventsTheTruthIsAppliedAndTheEventsAreOnlyReported) {
  const ToleranceSample s = EventfulSample();
  Scenario scenario;
  scenario.mass_kg = 500;
  scenario.tolerance_events = false;
  scenario.faults.kill_node = 3;
  scenario.faults.kill_at_ns = 2'000'000'000;
  std::string error;
  ASSERT_TRUE(ApplyToleranceSample(s, 1.0, 11.0, &scenario, &error)) << error;
  EXPECT_NEAR(scenario.carried_mass_kg, 550.0, 1e-12);
  EXPECT_EQ(scenario.plant_axial_stiffness_factor[5], 1.2);
  EXPECT_EQ(scenario.faults.kill_node, 3);  // the scenario's own, untouched
  EXPECT_EQ(scenario.faults.kill_at_ns, 2'000'000'000);
  EXPECT_TRUE(scenario.faults.sensors.empty());
  const auto j = nlohmann::json::parse(ToleranceSampleJson(s, scenario));
  EXPECT_EQ(j.at("events_injected"), false);
  EXPECT_EQ(j.at("restart").at("node"), 4);
  EXPECT_TRUE(j.at("restart").at("at_s").is_null());
  EXPECT_EQ(j.at("gauge_failure").at("kind"), "drift");
  EXPECT_FALSE(j.at("gauge_failure").contains("at_s"));
}

TEST(ToleranceSample, WhatTheScenarioAlreadyInjectsIsNotOverwritten) {
  ToleranceSample s;
  s.cable_count = 8;
  s.restart_node = 1;
  Scenario killed;
  killed.faults.kill_node = 3;
  std::string error;
  EXPECT_FALSE(ApplyToleranceSample(s, 0, 10, &killed, &error));
  EXPECT_NE(error.find("the killed winch 3 (--kill-winch) cannot be injected together"), std::string::npos) << error;
  Scenario carried;
  carried.carried_mass_kg = 600;
  EXPECT_FALSE(ApplyToleranceSample(ToleranceSample{}, 0, 10, &carried, &error));
  EXPECT_NE(error.find("carried_mass_kg = 600"), std::string::npos) << error;
  ToleranceSample slow;
  slow.cable_count = 1;
  slow.sensors[0].tension.delay_ns = 1'000'001;
  Scenario nominal;
  EXPECT_FALSE(ApplyToleranceSample(slow, 0, 10, &nominal, &error));
  EXPECT_NE(error.find("winch 1's sensor delay 0.001000001 s is more than the control period 0.001 s"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace cdpr::sim
