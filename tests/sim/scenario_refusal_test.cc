// The run set-up's refusals that need the built trajectory (its duration against max_duration_s, fault times
// inside the run) or the command line's overrides (stiffness_calibration with planned feedback): exit 2 before
// anything runs, with the key or option named.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "coordinator/trajectory.h"
#include "sim/scenario.h"
#include "sim/scenario_robot.h"
#include "sim/simulation.h"
#include "sim_test_support.h"

namespace cdpr::sim {
namespace {

Scenario ShortMove() {
  return test_support::LoadScenarioOrFail(std::string(CDPR_SIM_TEST_SCENARIO_DIR) + "/short-move.json");
}

double DurationOf(const Scenario& s) {
  coordinator::Trajectory t;
  std::string error;
  EXPECT_TRUE(t.Build(s.waypoints_com_m, s.limits, s.dwell_s, s.start_hold_s, s.end_hold_s, &error)) << error;
  return t.duration_s();
}

// Set-up only: every case here is refused before a winch starts.
std::string Refusal(const Scenario& s) {
  RunOptions o;
  o.bus_uri = "inproc:refusal";
  Summary sum;
  EXPECT_EQ(RunSimulation(s, o, &sum), 2) << sum.error;
  EXPECT_EQ(sum.simulated_s, 0.0);
  return sum.error;
}

TEST(RunDuration, ADurationAtTheBoundFitsAndJustAboveIsRefused) {
  Scenario s = ShortMove();
  s.max_duration_s = 600;
  EXPECT_EQ(CheckRunDuration(s, 600.0), "");
  EXPECT_EQ(CheckRunDuration(s, std::nextafter(600.0, 1e9)).rfind("the run would last 600", 0), 0u);
  // Through the set-up: at the bound the duration passes (and the kill at its end is what is refused) ...
  s.max_duration_s = DurationOf(s);
  s.faults.kill_node = 3;
  s.faults.kill_at_ns = static_cast<std::int64_t>(std::ceil(s.max_duration_s * 1e9));
  EXPECT_EQ(Refusal(s).rfind("--kill-winch at ", 0), 0u);
  // ... and just below it the duration is refused first.
  s.max_duration_s = std::nextafter(s.max_duration_s, 0.0);
  EXPECT_NE(Refusal(s).find("more than max_duration_s"), std::string::npos);
}

TEST(RunDuration, ALongRunIsRefusedNamingTheKeyThatMakesItLong) {
  Scenario s = ShortMove();
  s.end_hold_s = 1e9;
  EXPECT_EQ(Refusal(s).find("the run would last 1000000"), 0u);
  EXPECT_NE(Refusal(s).find("more than max_duration_s = 600 s (end_hold_s = 1000000000 s)"), std::string::npos)
      << Refusal(s);

  s = ShortMove();
  s.limits.velocity_max_m_per_s = 1e-9;
  EXPECT_NE(Refusal(s).find("(the motion (velocity_max_m_per_s = 1e-09, acceleration_max_m_per_s2 = 0.5)"),
            std::string::npos)
      << Refusal(s);

  s = ShortMove();
  s.mass_sweep_kg.assign(300, 500.0);  // 300 steps of 3 s
  EXPECT_NE(Refusal(s).find("(mass_sweep_kg x sweep_step_s = 900 s)"), std::string::npos) << Refusal(s);

  // A pose CSV whose last row is far away is refused before its feasibility check steps through it.
  const std::string csv = ::testing::TempDir() + "/far_row.csv";
  std::ofstream(csv) << "t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg\n0,0,0,1,0,0,0\n1e9,0,0,1,0,0,0\n";
  s = ShortMove();
  s.waypoints_com_m.clear();
  std::string error;
  ASSERT_TRUE(coordinator::LoadPoseCsv(csv, &s.poses, &error)) << error;
  s.trajectory_csv = csv;
  EXPECT_NE(Refusal(s).find("(trajectory_csv's last row at t = 1000000000 s)"), std::string::npos) << Refusal(s);
}

TEST(FaultTimes, EveryFaultMustStartBeforeTheRunsEnd) {
  const double end_s = 10.0;
  const std::int64_t end_ns = 10'000'000'000;
  struct Case {
    const char* option;
    void (*set)(FaultPlan&, std::int64_t);
  };
  for (const Case& c : {
           Case{"--kill-winch", [](FaultPlan&f, std::int64_t t) { f.kill_node = 1, f.kill_at_ns = t; }},
           Case{"--stop-coordinator", [](FaultPlan&f, std::int64_t t) { f.coordinator_stop_ns = t; }},
           Case{"--slack", [](FaultPlan&f, std::int64_t t) { f.slack_node = 2, f.slack_at_ns = t; }},
           Case{"--overload", [](FaultPlan&f, std::int64_t t) { f.overload_kg = 50, f.overload_at_ns = t; }},
           Case{"--burst", [](FaultPlan&f, std::int64_t t) { f.bus.burst_from_ns = t, f.bus.burst_length_ns = 1; }},
           Case{"--sensor-nan",
                [](FaultPlan&f, std::int64_t t) {
                  f.sensors.push_back(SensorFault{});
                  f.sensors.back().node = 1;
                  f.sensors.back().failure.kind = SensorFailure::kNotANumber;
                  f.sensors.back().failure.from_ns = t;
                }},
           Case{"--kill-winch's restart",
                [](FaultPlan&f, std::int64_t t) {
                  f.kill_node = 1, f.kill_at_ns = 1'000'000'000, f.restart_after_ns = t - 1'000'000'000;
                }},
       }) {
    FaultPlan before, at;
    c.set(before, end_ns - 1);
    c.set(at, end_ns);
    EXPECT_EQ(CheckFaultTimes(before, end_s), "") << c.option;
    EXPECT_EQ(CheckFaultTimes(at, end_s),
              std::string(c.option) + " at 10 s: at or after the run's end (the trajectory lasts 10 s)");
  }
  EXPECT_EQ(CheckFaultTimes(FaultPlan{}, end_s), "");
}

TEST(FaultTimes, AKillAfterTheRunIsRefusedBySetUp) {
  Scenario s = ShortMove();
  s.faults.kill_node = 3;
  s.faults.kill_at_ns = 1'000'000'000'000;
  EXPECT_EQ(Refusal(s).rfind("--kill-winch at 1000 s: at or after the run's end (the trajectory lasts ", 0), 0u);
}

TEST(CalibrationRefusal, PlannedFeedbackSetAfterLoadingIsRefusedBySetUp) {
  Scenario s = test_support::LoadScenarioOrFail(std::string(CDPR_SIM_TEST_SCENARIO_DIR) + "/ea0-calibration.json");
  s.feedback = winch::FeedbackUse::kPlannedTension;  // what cdpr_sim --feedback planned does
  EXPECT_EQ(Refusal(s),
            "'stiffness_calibration' needs measured or blend feedback: planned feedback uses no sensor, so it would "
            "calibrate nothing");
  s.stiffness_calibration.duration_s = 0;  // --no-stiffness-calibration
  EXPECT_EQ(CalibrationRefusal(s), "");
}

TEST(WinchParameters, AnUnknownNameGetsTheNearestFirmwareParameter) {
  Scenario s = ShortMove();
  s.winch_parameters = {{"length_max", 20.0}};
  winch::WinchConfig config;
  std::string error;
  EXPECT_FALSE(ApplyWinchParameters(s, &config, &error));
  EXPECT_EQ(error,
            "scenario: winch_parameters 'length_max' is not a firmware parameter (winch/config.h) (did you mean "
            "'length_max_m'?)");
}

}  // namespace
}  // namespace cdpr::sim
