// Whole-robot lockstep runs in-process (coordinator + 8 firmware winches + plant) on a short move, and the
// fault-injection outcomes (docs/simulation.md, Fault injection). Every expected bound is stated here with its reason;
// none is taken from the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "sim/scenario.h"
#include "sim/simulation.h"
#include "sim_test_support.h"

namespace cdpr::sim {
namespace {

constexpr double kExchangeS = 0.004;         // protocol: Sync / setpoints / feedback every 4 ms
constexpr double kControlS = 0.001;          // winch control period
constexpr double kFeedbackTimeoutS = 0.030;  // coordinator: no feedback for 30 ms
constexpr double kSensorTimeoutS = 0.005;    // winch: no new sensor sample for 5 ms
constexpr double kSetpointTimeoutS = 0.020;  // winch: no setpoint for 20 ms

Scenario ShortMove() {
  Scenario s;
  std::string error;
  EXPECT_TRUE(LoadScenario(std::string(CDPR_SIM_TEST_SCENARIO_DIR) + "/short-move.json", &s, &error)) << error;
  return s;
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string OutDir(const std::string& name) { return std::string(::testing::TempDir()) + "/cdpr_sim_test_" + name; }

Summary RunSim(const Scenario& s, int expected_rc, const std::string& out = "") {
  RunOptions o;
  o.bus_uri = "inproc:test";
  o.out_dir = out;
  Summary sum;
  EXPECT_EQ(RunSimulation(s, o, &sum), expected_rc) << SummaryText(sum);
  EXPECT_TRUE(sum.error.empty()) << sum.error;
  return sum;
}

void ExpectEveryWinchStopped(const Summary& sum) {
  ASSERT_EQ(sum.final_winch_states.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    const int st = sum.final_winch_states[i];
    EXPECT_TRUE(st == 3 || st == 4) << "winch " << i + 1 << " state " << st << " (3 hold, 4 fault)";
  }
}

// After the coordinator's hold (sent at detection) reaches every winch (next tick), brakes stop the drums;
// the quasi-static platform can then only move by what happened during that tick at the detection speed,
// plus the re-equilibration of the statics (sub-micrometre). 0.1 mm margin.
void ExpectMotionAfterDetectionBounded(const Summary& sum) {
  ASSERT_TRUE(sum.motion_after_detection_mm.has_value());
  const double bound_mm = sum.speed_at_detection_m_per_s.value() * 1e3 * (2 * kControlS + kExchangeS) + 0.1;
  EXPECT_LE(sum.motion_after_detection_mm.value(), bound_mm);
}

TEST(SimRun, ShortMoveTracksWithinMillimetresAndStaysInBounds) {
  const Summary sum = RunSim(ShortMove(), 0);
  EXPECT_TRUE(sum.completed);
  EXPECT_TRUE(sum.faults.empty());
  // papers/000 Fig. 3: the order-2/3 models place the platform within about a millimetre.
  EXPECT_LT(sum.tracking_max_mm, 3.0);
  EXPECT_LT(sum.final_dx_mm, 1.0);
  for (int i = 0; i < sum.cable_count; ++i) {
    EXPECT_GE(sum.tension_min_n[static_cast<std::size_t>(i)], sum.tension_bound_min_n);
    EXPECT_LE(sum.tension_max_n[static_cast<std::size_t>(i)], sum.tension_bound_max_n);
  }
  // docs/protocol.md budget: Sync + 8 setpoints + 8 feedbacks per 4 ms = 54.5 %, heartbeats included.
  EXPECT_GT(sum.bus_load_percent, 50.0);
  EXPECT_LT(sum.bus_load_percent, 60.0);
  EXPECT_EQ(sum.deadline_misses, 0u);
  ExpectEveryWinchStopped(sum);  // the coordinator holds them at the end
}

// short-move ends 0.5 s after its move: no rest of 3 s to measure the residual motion on, and no fault. Those
// figures are null in the JSON and "not measured" with the reason in the text; the hold's dX is measured.
TEST(SimRun, FiguresARunDidNotReachAreNullWithTheReason) {
  const Summary sum = RunSim(ShortMove(), 0);
  EXPECT_FALSE(sum.residual_motion_mm.has_value());
  EXPECT_FALSE(sum.residual_motion_under_feedback_mm.has_value());
  EXPECT_FALSE(sum.motion_after_detection_mm.has_value());
  ASSERT_TRUE(sum.dx_at_hold_mm.has_value());
  const nlohmann::json j = nlohmann::json::parse(SummaryJson(sum));
  for (const char* key :
       {"residual_motion_mm", "residual_motion_under_feedback_mm", "motion_after_detection_mm", "injected_at_s",
        "detection_latency_s", "speed_at_detection_m_per_s", "restart_length_jump_mm", "motion_after_restart_mm",
        "resumed_at_s", "tracking_after_resume_max_mm", "feedback_damping_ratio", "calibration_refused"}) {
    EXPECT_TRUE(j.at(key).is_null()) << key << " = " << j.at(key);
  }
  EXPECT_TRUE(j.at("dX_at_hold_mm").is_number());
  EXPECT_EQ(j.at("failures"), nlohmann::json::array());
  const std::string text = SummaryText(sum);
  EXPECT_NE(text.find("residual motion 3 s after the last move: not measured (no rest of at least 3 s after the "
                      "last move)\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(", residual motion before it not measured (no rest of at least 3 s after the last move "
                      "before the hold), motion after it "),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("-1.000"), std::string::npos) << text;
}

TEST(SimRun, SameSeedGivesByteIdenticalLogsAndAnotherSeedDoesNot) {
  Scenario s = ShortMove();
  RunSim(s, 0, OutDir("seed_a"));
  RunSim(s, 0, OutDir("seed_b"));
  s.seed = 2;
  RunSim(s, 0, OutDir("seed_c"));
  const std::string a = ReadFile(OutDir("seed_a") + "/log.csv");
  ASSERT_GT(a.size(), 10000u);
  EXPECT_EQ(a, ReadFile(OutDir("seed_b") + "/log.csv"));
  EXPECT_NE(a, ReadFile(OutDir("seed_c") + "/log.csv"));  // sensor noise differs
}

TEST(SimFaults, RandomFrameLossOfFivePercentIsRiddenThrough) {
  Scenario s = ShortMove();
  s.faults.bus.loss_probability = 0.05;
  const Summary sum = RunSim(s, 0);
  EXPECT_TRUE(sum.completed);
  EXPECT_GT(sum.bus_dropped, 0u);
  EXPECT_LT(sum.tracking_max_mm, 3.0);
}

TEST(SimFaults, LossBurstStopsEveryWinchWithinTheTimeouts) {
  Scenario s = ShortMove();
  s.faults.bus.burst_from_ns = 1'500'000'000;
  s.faults.bus.burst_length_ns = 100'000'000;
  const Summary sum = RunSim(s, 1);
  ASSERT_FALSE(sum.faults.empty());
  EXPECT_EQ(sum.faults.front().code, "feedback_timeout");
  EXPECT_LE(sum.detection_latency_s.value(), kFeedbackTimeoutS + kExchangeS);
  // The winches hear nothing either: each holds on its own setpoint timeout.
  EXPECT_LE(sum.all_hold_latency_s.value(), kSetpointTimeoutS + kExchangeS + kControlS);
  for (const std::string& f : sum.final_winch_faults) EXPECT_EQ(f, "setpoint_timeout");
  ExpectEveryWinchStopped(sum);
  ExpectMotionAfterDetectionBounded(sum);
}

TEST(SimFaults, DelayAndJitterAreRiddenThrough) {
  Scenario s = ShortMove();
  s.faults.bus.delay_ns = 2'000'000;
  s.faults.bus.jitter_ns = 1'000'000;
  const Summary sum = RunSim(s, 0);
  EXPECT_TRUE(sum.completed);
  EXPECT_LT(sum.tracking_max_mm, 3.0);
}

TEST(SimFaults, DuplicatedFramesAreIgnored) {
  Scenario s = ShortMove();
  const Summary clean = RunSim(s, 0);
  s.faults.bus.duplicate_probability = 0.1;
  const Summary sum = RunSim(s, 0);
  EXPECT_GT(sum.bus_duplicated, 0u);
  EXPECT_TRUE(sum.completed);
  // Sequence counters make a duplicate a no-op: the motion is the same as without duplicates.
  EXPECT_NEAR(sum.tracking_max_mm, clean.tracking_max_mm, 1e-9);
  EXPECT_NEAR(sum.final_dx_mm, clean.final_dx_mm, 1e-9);
}

// Winch `node` fell silent (killed, or its controller bus off): the coordinator's first fault names it
// (feedback_timeout within its timeout and an exchange), every winch holds within two control periods of that,
// and after the coordinator's recovery the winch's reference starts at its measured length (1 encoder count is
// 6.5 um), the restart in place moves the platform by at most 0.5 mm until the trajectory resumes (the rejoin's
// bound: it holds every winch where it stands once the platform is at rest), and the resumed trajectory runs
// to its end: completed, no second fault, every winch holding at the end.
void ExpectSilentWinchStoppedAllAndCameBack(const Summary& sum, int node) {
  ASSERT_FALSE(sum.faults.empty());
  EXPECT_EQ(sum.faults.front().node, node);
  EXPECT_EQ(sum.faults.front().code, "feedback_timeout");
  EXPECT_LE(sum.detection_latency_s.value(), kFeedbackTimeoutS + kExchangeS);
  EXPECT_LE(sum.all_hold_latency_s.value(), sum.detection_latency_s.value() + 2 * kControlS);
  ASSERT_TRUE(sum.restart_length_jump_mm.has_value());
  EXPECT_LT(sum.restart_length_jump_mm.value(), 0.01);
  ASSERT_TRUE(sum.motion_after_rejoin_mm.has_value());
  EXPECT_LE(sum.motion_after_rejoin_mm.value(), 0.5);
  ASSERT_TRUE(sum.resumed_at_s.has_value());
  EXPECT_TRUE(sum.completed);
  EXPECT_EQ(sum.faults.size(), 1u);
  for (int st : sum.final_winch_states) EXPECT_EQ(st, 3);
  ASSERT_TRUE(sum.tracking_after_resume_max_mm.has_value());
}

TEST(SimFaults, KilledWinchIsReportedAllHoldAndTheRestartResynchronisesWithoutAJump) {
  Scenario s = ShortMove();
  s.faults.kill_node = 3;
  s.faults.kill_at_ns = 1'500'000'000;
  s.faults.restart_after_ns = 500'000'000;
  const Summary sum = RunSim(s, 1);
  ExpectSilentWinchStoppedAllAndCameBack(sum, 3);
  EXPECT_LT(sum.motion_after_detection_mm.value(), 2.0);
}

// Winch 3's CAN controller bus off for 0.3 s while the platform moves: it holds in the tick it sees the bus off,
// the coordinator finds it silent and holds every winch; back on the bus it reports why (bus_off, its count in
// the heartbeat), and once the platform is at rest the coordinator restarts every winch where it stands.
void ExpectBusOffHeldRejoinedAndCounted(Scenario s) {
  s.faults.bus_off_node = 3;
  s.faults.bus_off_at_ns = 1'500'000'000;
  s.faults.bus_off_length_ns = 300'000'000;
  const Summary sum = RunSim(s, 1);
  ExpectSilentWinchStoppedAllAndCameBack(sum, 3);
  EXPECT_EQ(sum.faults.front().winch_code, "bus_off");
  EXPECT_LE(sum.first_hold_latency_s.value(), kControlS);  // the bus-off winch itself, in the tick it sees it
  const std::vector<int> counts = {0, 0, 1, 0, 0, 0, 0, 0};
  EXPECT_EQ(sum.bus_off_counts, counts);
  EXPECT_NE(SummaryText(sum).find("bus off: winch 3's CAN controller from 1.500 s for 0.300 s"), std::string::npos);
}

TEST(SimFaults, BusOffWinchHoldsRejoinsWithoutAJumpAndIsCounted) { ExpectBusOffHeldRejoinedAndCounted(ShortMove()); }

// The same on the dynamic platform (the main run's plant): braked in motion it swings by ~40 mm, and the
// rejoin waits for it to stop.
TEST(SimFaults, BusOffOnTheDynamicPlatformRejoinsOnceAtRestWithoutAJump) {
  Scenario s = ShortMove();
  s.platform = PlatformModel::kDynamic;
  ExpectBusOffHeldRejoinedAndCounted(s);
}

TEST(SimFaults, StoppedCoordinatorMakesEveryWinchHold) {
  Scenario s = ShortMove();
  s.faults.coordinator_stop_ns = 1'500'000'000;
  const Summary sum = RunSim(s, 1);
  EXPECT_FALSE(sum.completed);
  EXPECT_LE(sum.first_hold_latency_s.value(), kSetpointTimeoutS + kExchangeS);
  EXPECT_LE(sum.all_hold_latency_s.value(), kSetpointTimeoutS + kExchangeS);
  for (const std::string& f : sum.final_winch_faults) EXPECT_EQ(f, "setpoint_timeout");
  ExpectEveryWinchStopped(sum);
}

struct SensorCase {
  const char* name;
  SensorFault::Channel channel;
  SensorFailure kind;
  double noisy_stddev;
  const char* winch_code;
  double latency_bound_s;
  const char* alternative_code = "";  // the protocol also names the stale case on its own (newer DBC)
};

void PrintTo(const SensorCase& c, std::ostream* os) { *os << c.name; }

class SimSensorFaults : public ::testing::TestWithParam<SensorCase> {};

TEST_P(SimSensorFaults, AreReportedWithTheNodeAndEveryWinchHolds) {
  const SensorCase& c = GetParam();
  Scenario s = ShortMove();
  SensorFault f;
  f.node = 2;
  f.channel = c.channel;
  f.failure.kind = c.kind;
  f.failure.from_ns = 1'500'000'000;
  f.failure.noisy_stddev = c.noisy_stddev;
  s.faults.sensors.push_back(f);
  s.gauge_fallback = false;  // a stuck gauge is then its winch's fault (with it: SimGaugeLoss below)
  const Summary sum = RunSim(s, 1);
  ASSERT_FALSE(sum.faults.empty());
  EXPECT_EQ(sum.faults.front().node, 2);
  const std::string& code = sum.faults.front().winch_code;
  if (c.kind == SensorFailure::kNoisy && sum.faults.front().code == "tension_noisy") {
    // The coordinator's noise check (one feedback frame, 4 ms) may name it before the winch's range check.
    EXPECT_EQ(code, "");
  } else {
    EXPECT_EQ(sum.faults.front().code, "winch_fault");
    EXPECT_TRUE(code == c.winch_code || code == c.alternative_code) << code;
  }
  EXPECT_LE(sum.detection_latency_s.value(), c.latency_bound_s);
  EXPECT_LE(sum.all_hold_latency_s.value(), sum.detection_latency_s.value() + 2 * kControlS);
  EXPECT_EQ(sum.final_winch_states[1], 4);  // the faulty winch: fault (drive off, brake on)
  ExpectEveryWinchStopped(sum);
  ExpectMotionAfterDetectionBounded(sum);
}

// A drift looks like a load to the winch: only the statics of all eight tensions show it. 200 N/s on gauge 3
// from 1 s is named once the low-passed estimate (1 s lag) passes its limit, which is what the tolerances allow
// it at these poses (150 to 230 N: the worst case of every gauge's tolerated errors).
Scenario ShortMoveWithGauge3(SensorFailure kind, std::int64_t from_ns, double drift_per_s = 0) {
  Scenario s = ShortMove();
  SensorFault f;
  f.node = 3;
  f.channel = SensorFault::Channel::kTension;
  f.failure.kind = kind;
  f.failure.from_ns = from_ns;
  f.failure.drift_per_s = drift_per_s;
  s.faults.sensors.push_back(f);
  return s;
}

Scenario DriftingGauge3() { return ShortMoveWithGauge3(SensorFailure::kDrifting, 1'000'000'000, 200.0); }

// The plant's cables within the robot's bounds over the run, and every drum braked at its end.
void ExpectWithinBoundsAndHolding(const Summary& sum) {
  for (int i = 0; i < sum.cable_count; ++i) {
    EXPECT_GE(sum.tension_min_n[static_cast<std::size_t>(i)], sum.tension_bound_min_n) << "cable " << i + 1;
    EXPECT_LE(sum.tension_max_n[static_cast<std::size_t>(i)], sum.tension_bound_max_n) << "cable " << i + 1;
  }
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(sum.final_winch_states[i], 3) << "winch " << i + 1 << " holds";
}

// limit / rate + the filter's lag: (150 .. 230 N) / 200 N/s + 1 s, and one exchange.
void ExpectNamedWhenBeyondItsLimit(const Summary& sum) {
  ASSERT_TRUE(sum.detection_latency_s.has_value());
  EXPECT_GE(*sum.detection_latency_s, 150.0 / 200 + 1.0 - 0.1);
  EXPECT_LE(*sum.detection_latency_s, 230.0 / 200 + 1.0 + 0.1);
}

// A run that completes degraded, without a fault, by one fallback on gauge 3 with `code`; that fallback.
GaugeFallbackRecord TheOneFallbackOnGauge3(const Summary& sum, const std::string& code) {
  EXPECT_TRUE(sum.completed);
  EXPECT_TRUE(sum.faults.empty());
  EXPECT_EQ(sum.gauge_fallbacks.size(), 1u);
  if (sum.gauge_fallbacks.empty()) return {};
  const GaugeFallbackRecord& f = sum.gauge_fallbacks.front();
  EXPECT_EQ(f.node, 3);
  EXPECT_EQ(f.code, code);
  return f;
}

TEST(SimGaugeCrossCheck, ADriftingGaugeIsNamedAndItsWinchFallsBackToPlannedTensionTheRunDegraded) {
  const Summary sum = RunSim(DriftingGauge3(), 3);
  const GaugeFallbackRecord f = TheOneFallbackOnGauge3(sum, "tension_inconsistent");
  ExpectNamedWhenBeyondItsLimit(sum);
  // The write goes out at once and the winch answers in its next cycle: in force by the next exchange.
  ASSERT_TRUE(f.in_force_s.has_value());
  EXPECT_GE(*f.in_force_s, f.time_s);
  EXPECT_LE(*f.in_force_s, f.time_s + kExchangeS + 1e-9);
  // The plant's cables stay within the robot's bounds while the gauge's drift (380 N by the naming) is in the
  // correction and while it fades, and every drum ends braked by the trajectory's end.
  ExpectWithinBoundsAndHolding(sum);
}

TEST(SimGaugeCrossCheck, WithoutTheFallbackADriftingGaugeStopsTheRunAndEveryWinchHolds) {
  Scenario s = DriftingGauge3();
  s.gauge_fallback = false;
  const Summary sum = RunSim(s, 1);
  ASSERT_FALSE(sum.faults.empty());
  EXPECT_EQ(sum.faults.front().node, 3);
  EXPECT_EQ(sum.faults.front().code, "tension_inconsistent");
  EXPECT_TRUE(sum.gauge_fallbacks.empty());
  ExpectNamedWhenBeyondItsLimit(sum);
  ExpectEveryWinchStopped(sum);
  // Without the drift the same run completes: nothing is named on a machine within its tolerances.
  EXPECT_TRUE(RunSim(ShortMove(), 0).completed);
}

// A stuck gauge with the fallback: its winch reports it lost at the sensor timeout and goes on with planned
// tension; the coordinator confirms it and watches that cable's tension through the statics; the run completes,
// degraded. The statics' tension of cable 3 over the run after the loss against the plant's over the whole run
// (the same but for the 0.8 s at rest before it): within 20 N at both ends. What bounds it: this plant has no
// gauge errors, so the estimate is off by the model's statics (the planned pose and motion in place of the
// platform's) and the 1 s filter's lag on a tension that changes by 62 N over the move; measured 9 N.
TEST(SimGaugeLoss, AStuckGaugeGoesOnPlannedTensionItsCableWatchedFromTheStaticsAndTheRunCompletesDegraded) {
  const Summary sum = RunSim(ShortMoveWithGauge3(SensorFailure::kStuck, 800'000'000), 3);
  const GaugeFallbackRecord g = TheOneFallbackOnGauge3(sum, "tension_gauge_lost");
  EXPECT_NEAR(g.time_s, 0.8 + kSensorTimeoutS + kControlS, kControlS + 1e-9);
  ASSERT_TRUE(sum.detection_latency_s.has_value());
  EXPECT_LE(*sum.detection_latency_s, kSensorTimeoutS + 2 * kControlS);
  ASSERT_TRUE(g.in_force_s.has_value());
  EXPECT_LE(*g.in_force_s, g.time_s + kExchangeS + 1e-9);
  ASSERT_TRUE(g.statics_tension_min_n.has_value());
  EXPECT_NEAR(*g.statics_tension_min_n, sum.tension_min_n[2], 20.0);
  EXPECT_NEAR(*g.statics_tension_max_n, sum.tension_max_n[2], 20.0);
  ExpectWithinBoundsAndHolding(sum);
}

// A gauge that reads no number, or whose driver reports an error, is lost at its first such sample (one tick
// to see it), with no silence to tell: the detail is empty. The run completes degraded as for a stuck one.
TEST(SimGaugeLoss, AGaugeReadingNoNumberOrReportingAnErrorIsLostAtOnce) {
  for (const SensorFailure kind : {SensorFailure::kNotANumber, SensorFailure::kReportsFault}) {
    SCOPED_TRACE(static_cast<int>(kind));
    const Summary sum = RunSim(ShortMoveWithGauge3(kind, 800'000'000), 3);
    const GaugeFallbackRecord g = TheOneFallbackOnGauge3(sum, "tension_gauge_lost");
    EXPECT_NEAR(g.time_s, 0.8 + kControlS, kControlS + 1e-9);
    EXPECT_TRUE(g.gauge_lost);
    EXPECT_TRUE(std::isnan(g.detail));
    ExpectWithinBoundsAndHolding(sum);
  }
}

// The platform carries 450 kg, the coordinator plans 500 kg (feedback-payload-450), and gauge 3 sticks at 10 s:
// its cable then carries the plan's tension, the plan's mass off by 50 kg. The other seven gauges' statics give
// the carried mass, and the plan fades to it: 450.0 kg within 0.5 kg (what bounds it: the 2 N gauges through the
// check's 1 s mean, well under 0.1 kg, and its model's statics at the planned pose and motion), and dX at rest
// within 0.1 mm. Without it (the plan's 500 kg) the same run ends 2.09 mm off: the stuck cable's stretch.
TEST(SimGaugeLoss, AFallenBackCableIsPlannedForTheCarriedMassTheOtherGaugesGive) {
  Scenario s = test_support::LoadBuiltInScenarioOrFail("feedback-payload-450");
  SensorFault f;
  f.node = 3;
  f.channel = SensorFault::Channel::kTension;
  f.failure.kind = SensorFailure::kStuck;
  f.failure.from_ns = 10'000'000'000;
  s.faults.sensors.push_back(f);
  const Summary sum = RunSim(s, 3);
  TheOneFallbackOnGauge3(sum, "tension_gauge_lost");
  ASSERT_TRUE(sum.fallback_mass_kg.has_value());
  EXPECT_NEAR(*sum.fallback_mass_kg, 450.0, 0.5);
  EXPECT_LE(sum.final_dx_mm, 0.1);
  ExpectWithinBoundsAndHolding(sum);
}

INSTANTIATE_TEST_SUITE_P(
    EachFailure, SimSensorFaults,
    ::testing::Values(
        // Stuck: no new sample; found when the sensor timeout runs out (+ one tick to see it).
        SensorCase{"stuck_tension", SensorFault::Channel::kTension, SensorFailure::kStuck, 0, "tension_sensor_fault",
                   kSensorTimeoutS + 2 * kControlS, "tension_sensor_stale"},
        // NaN: the first sample after the failure, in the next tick.
        SensorCase{"nan_slope", SensorFault::Channel::kSlope, SensorFailure::kNotANumber, 0, "slope_not_finite",
                   2 * kControlS},
        // Noisy (sigma 5000 N around ~1500 N): a reading below 0 N within a few samples (P = 0.38 each).
        SensorCase{"noisy_tension", SensorFault::Channel::kTension, SensorFailure::kNoisy, 5000, "tension_out_of_range",
                   20 * kControlS},
        SensorCase{"reports_fault", SensorFault::Channel::kTension, SensorFailure::kReportsFault, 0,
                   "tension_sensor_fault", 2 * kControlS}),
    [](const ::testing::TestParamInfo<SensorCase>& i) { return std::string(i.param.name); });

TEST(SimFaults, SlackCableIsReportedAndEveryWinchHolds) {
  Scenario s = ShortMove();
  s.faults.slack_node = 4;
  s.faults.slack_at_ns = 1'500'000'000;
  const Summary sum = RunSim(s, 1);
  ASSERT_FALSE(sum.faults.empty());
  EXPECT_EQ(sum.faults.front().node, 4);
  EXPECT_EQ(sum.faults.front().winch_code, "slack_cable");
  // The cable slips at 0.5 m/s; its tension (~1500 N, stiffness EA/L ~ 3e4 N/m) falls below 100 N after
  // ~5 cm if it carried the load alone; the platform's redistribution makes it longer: stated 0.3 s.
  EXPECT_LE(sum.detection_latency_s.value(), 0.3);
  EXPECT_EQ(sum.final_winch_faults[3], "slack_cable");
  ExpectEveryWinchStopped(sum);
  ExpectMotionAfterDetectionBounded(sum);
}

TEST(SimFaults, OverTensionIsReportedAndEveryWinchHolds) {
  Scenario s = ShortMove();
  s.faults.overload_at_ns = 1'500'000'000;
  s.faults.overload_kg = 1500;  // 2000 kg in all: tensions ~4x, above the 5000 N bound, below the sensor's 10 kN
  const Summary sum = RunSim(s, 1);
  ASSERT_FALSE(sum.faults.empty());
  EXPECT_EQ(sum.faults.front().winch_code, "over_tension");
  EXPECT_LE(sum.detection_latency_s.value(), 3 * kControlS);
  ExpectEveryWinchStopped(sum);
  ExpectMotionAfterDetectionBounded(sum);
}

}  // namespace
}  // namespace cdpr::sim
