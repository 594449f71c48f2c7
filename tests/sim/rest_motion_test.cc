// What moves the platform at rest with measured feedback (docs/feedback_design.md, section 4): the summary
// splits the residual motion at the coordinator's hold. Under feedback the platform only settles (the
// estimator's low-pass tail); the sensor noise that the direct part passes into every drum's length shows
// only when the hold brakes the drums at their instantaneous lengths and the platform moves to that
// snapshot's equilibrium.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim/scenario.h"
#include "sim/simulation.h"
#include "sim/tolerance_envelope.h"
#include "sim_test_support.h"

namespace cdpr::sim {
namespace {

// hold-after-move with feedback-main's 5 s end hold: the residual motion's window is its last 2 s.
Scenario ShortMoveThenFiveSecondsAtRest() {
  Scenario s = test_support::LoadScenarioOrFail(std::string(CDPR_SIM_TEST_SCENARIO_DIR) + "/hold-after-move.json");
  s.end_hold_s = 5.0;
  return s;
}

Summary RunAtRest(const Scenario& s, const std::string& out_dir = "") {
  RunOptions o;
  o.bus_uri = "inproc:rest_motion";
  o.out_dir = out_dir;
  Summary sum;
  EXPECT_EQ(RunSimulation(s, o, &sum), 0) << SummaryText(sum) << sum.error;
  EXPECT_TRUE(sum.completed);
  return sum;
}

struct LogRow {
  double time_s = 0;
  std::array<double, 3> reached_m{};
  bool all_operational = false;
  bool any_operational = false;
};

// The CSV log (sim/csv_log.h): time, target xyz, reached xyz, error, bus load, then per winch
// l0_command, drum_length, tension, slope, state.
std::vector<LogRow> ReadLog(const std::string& path, int winches) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<LogRow> rows;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::vector<double> v;
    std::string cell;
    while (std::getline(cells, cell, ',')) v.push_back(std::stod(cell));
    LogRow r;
    r.time_s = v[0];
    r.reached_m = {v[4], v[5], v[6]};
    r.all_operational = true;
    for (int i = 0; i < winches; ++i) {
      const bool operational = v[9 + 5 * static_cast<std::size_t>(i) + 4] == 2.0;
      r.all_operational = r.all_operational && operational;
      r.any_operational = r.any_operational || operational;
    }
    rows.push_back(r);
  }
  return rows;
}

double DistanceMm(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) * 1e3;
}

TEST(RestMotion, TheHoldFiguresAreThePlatformsPositionWhenTheWinchesStopped) {
  // From the log of every tick, independently of the run's metrics: each drum brakes at the end of its own
  // settle, the last one after the last tick with a winch operational; the coordinator's hold (settle_and_hold) came
  // hold_settle_s before the coordinator saw them all braked, and the run ends 0.2 s after that. At rest the platform
  // moves less than 3 um in the 4 ms by which the coordinator sees a brake late; the log rounds Pc to 1 um. The model's
  // EA0 10 % low (and no calibration) leaves the platform 16 mm off its target, so the hold's position is not the
  // target's; the estimator at 0.3 Hz settles faster.
  Scenario s = ShortMoveThenFiveSecondsAtRest();
  s.model_axial_stiffness_factor = 0.9;
  s.winch_parameters.emplace_back("feedback_bandwidth_hz", 0.3);
  // A loop this fast is stable on the nominal plant only (its margin over cogiro_tolerances.json is below
  // the limit): the hold's figures are what this test is about.
  s.tolerances_file = kNoTolerances;
  // The direct share 0.5 and a null-space gain of 0.1 pass more of the gauges' noise into the drums than the
  // defaults (docs/robustness.md): the settle has noise to take out.
  s.winch_parameters.emplace_back("feedback_direct_share", 0.5);
  s.internal_force_gain = 0.1;
  s.log_period_s = 0.001;
  const std::string dir = ::testing::TempDir() + "/rest_motion_log";
  const Summary sum = RunAtRest(s, dir);
  const std::vector<LogRow> rows = ReadLog(dir + "/log.csv", sum.cable_count);
  ASSERT_GT(rows.size(), 100u);
  std::size_t braked = rows.size() - 1;  // the last row with a winch operational (they start pre-operational)
  while (braked > 0 && !rows[braked].any_operational) --braked;
  ASSERT_TRUE(rows[braked].any_operational);
  ASSERT_LT(braked + 1, rows.size()) << "no winch reported hold";
  // The run goes on 0.2 s after the coordinator saw every drum braked (one exchange, 4 ms, at most after).
  EXPECT_NEAR(rows.back().time_s - rows[braked].time_s, 0.2, 0.006);
  // The settle: at least the position loop's 5 time constants (5 / 50 per s), at most the stop from rest for
  // the largest move (2 sqrt(2 mm / 5 m/s^2) = 0.040 s) on top, and the 4 ms by which the coordinator sees it.
  ASSERT_TRUE(sum.hold_settle_s.has_value());
  EXPECT_GE(sum.hold_settle_s.value(), 0.1);
  EXPECT_LE(sum.hold_settle_s.value(), 0.1 + 0.040 + 0.004);
  const double hold_s = rows.back().time_s - 0.2 - sum.hold_settle_s.value();
  std::size_t hold = braked;
  while (hold > 0 && rows[hold].time_s > hold_s + 5e-4) --hold;
  const LogRow& at_hold = rows[hold];
  const std::array<double, 3> last_waypoint{s.waypoints_com_m.back().x(), s.waypoints_com_m.back().y(),
                                            s.waypoints_com_m.back().z()};
  EXPECT_NEAR(sum.motion_after_hold_mm.value(), DistanceMm(rows.back().reached_m, at_hold.reached_m), 0.005);
  EXPECT_NEAR(sum.dx_at_hold_mm.value(), DistanceMm(at_hold.reached_m, last_waypoint), 0.005);
  EXPECT_NEAR(sum.final_dx_mm, DistanceMm(rows.back().reached_m, last_waypoint), 0.002);
  // The window: from 3 s after the last move (the end hold's last 2 s) to the hold.
  double before_hold = 0;
  for (std::size_t k = 0; k <= hold; ++k) {
    if (rows[k].time_s > at_hold.time_s - 2.0 + 0.005) {
      before_hold = std::fmax(before_hold, DistanceMm(rows[k].reached_m, at_hold.reached_m));
    }
  }
  EXPECT_NEAR(sum.residual_motion_under_feedback_mm.value(), before_hold, 0.005);
  EXPECT_GT(before_hold, 0.01);  // the settling tail is in the window, not a vanishing figure
  EXPECT_GT(sum.dx_at_hold_mm.value(), 5.0);
  EXPECT_GT(std::fabs(sum.final_dx_mm - sum.dx_at_hold_mm.value()), 0.02);
  // With the rest, the figures are numbers in the JSON and the text.
  const nlohmann::json j = nlohmann::json::parse(SummaryJson(sum));
  EXPECT_DOUBLE_EQ(j.at("residual_motion_mm").get<double>(), sum.residual_motion_mm.value());
  EXPECT_DOUBLE_EQ(j.at("residual_motion_under_feedback_mm").get<double>(),
                   sum.residual_motion_under_feedback_mm.value());
  EXPECT_DOUBLE_EQ(j.at("motion_after_hold_mm").get<double>(), sum.motion_after_hold_mm.value());
  EXPECT_EQ(SummaryText(sum).find("not measured"), std::string::npos) << SummaryText(sum);
}

TEST(RestMotion, TheSettleKeepsTheSensorNoiseOutOfTheBrake) {
  // Seed 1, the scenario's default noise (2 N, 0.2 mrad). Measured 2026-12-25: under feedback the platform
  // settles by 0.097 mm in the window with the noise and 0.109 mm without (the noise's share there is what
  // the coordinator's null-space term, low-passed at 2 Hz, lets through). After the hold (settle_and_hold: the
  // drums settle on their low-passed targets, so the direct share's noise is not braked in) it moves 0.008 mm
  // with the noise and 0.009 mm without.
  const Scenario noisy = ShortMoveThenFiveSecondsAtRest();
  Scenario noiseless = noisy;
  noiseless.sensors.tension.noise_stddev = 0;
  noiseless.sensors.slope.noise_stddev = 0;
  const Summary with_noise = RunAtRest(noisy);
  const Summary without_noise = RunAtRest(noiseless);
  // 0.02 mm: twice the measured 0.012, a fifth of the settling itself.
  EXPECT_NEAR(with_noise.residual_motion_under_feedback_mm.value(),
              without_noise.residual_motion_under_feedback_mm.value(), 0.02);
  // 0.015 mm: the measured 0.008-0.009 mm with a margin of 0.006 mm for other seeds' noise.
  EXPECT_LT(with_noise.motion_after_hold_mm.value(), 0.015);
  EXPECT_LT(without_noise.motion_after_hold_mm.value(), 0.015);
}

}  // namespace
}  // namespace cdpr::sim
