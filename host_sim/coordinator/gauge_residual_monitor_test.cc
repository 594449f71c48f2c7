#include "coordinator/gauge_residual_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "statics/forward_statics.h"

namespace cdpr::coordinator {
namespace {

using robot::Vector3;

// The plant's truth for a CoGiRo platform of 500 kg (its centre of mass off the origin, as cogiro.json's): the exact
// elastic-catenary equilibrium of forward statics (host_sim/statics, not the monitor's code) for lengths a little
// shorter than the chords at `target`, and the readings a perfect gauge and slope sensor give there.
struct Truth {
  robot::RobotModel robot;
  robot::MassProperties body;
  statics::Equilibrium eq;
  robot::CableVector l0;
  GaugeReading readings[robot::kMaxCables];
};

Truth MakeTruth(const Vector3& target, double mass_kg) {
  Truth t;
  std::string error;
  EXPECT_EQ(robot::LoadRobotModel(robot::SharedDataPath("cogiro.json"), &t.robot, &error), robot::Status::kOk) << error;
  t.body.mass_kg = mass_kg;
  t.body.center_of_mass_m = {-0.034, -0.013, 0.264};  // cogiro.json's platform
  robot::Pose pose;
  pose.position_m = target;
  robot::CableGeometries g;
  EXPECT_EQ(robot::InverseKinematics(t.robot, pose, &g), robot::Status::kOk);
  t.l0.resize(t.robot.cable_count);
  for (int i = 0; i < t.robot.cable_count; ++i) t.l0(i) = g[i].chord_m * 0.9995;
  EXPECT_EQ(statics::SolveForwardStatics(t.robot, t.l0, t.body, pose, nullptr, &t.eq, &error), statics::Status::kOk)
      << error;
  for (int i = 0; i < t.robot.cable_count; ++i) {
    const auto& c = t.eq.cable[static_cast<std::size_t>(i)];
    t.readings[i] = {c.tension_a_n, std::atan2(c.vertical_force_a_n, c.horizontal_force_n), t.l0(i)};
  }
  return t;
}

// Feeds the same readings for `seconds` of 4 ms exchanges; the last verdict.
GaugeResidualVerdict Hold(GaugeResidualMonitor& monitor, const Truth& t, const GaugeReading* readings,
                          const robot::MassProperties& planned, double seconds) {
  GaugeResidualVerdict v;
  for (int k = 0; k < static_cast<int>(seconds / 0.004); ++k) {
    EXPECT_TRUE(monitor.Update(t.robot, t.eq.pose, planned, PlannedMotion{}, readings, &v));
  }
  return v;
}

TEST(GaugeResidualMonitor, PerfectGaugesLeaveNoErrorWhateverTheCarriedMass) {
  const Truth t = MakeTruth({0.5, -0.3, 1.5}, 500);
  for (double planned_kg : {400.0, 500.0, 600.0}) {  // the envelope's +-20 %: a nuisance, not a gauge error
    GaugeResidualMonitor monitor;
    robot::MassProperties planned = t.body;
    planned.mass_kg = planned_kg;
    const GaugeResidualVerdict v = Hold(monitor, t, t.readings, planned, 2.0);
    EXPECT_FALSE(v.inconsistent);
    // The statics converge to 1e-13 of the forces (kN): the estimate is exact to far below a newton.
    EXPECT_LT(std::fabs(v.error_n), 1e-6) << planned_kg;
  }
}

// A gauge that stopped delivering sends its last reading; every cable's hypothesis is fitted, so each
// cable's tension comes back from the others through the statics: exactly, whatever its frozen reading and the
// carried mass (a nuisance, which comes back too), and with every cable's estimate, not only the best fit's.
TEST(GaugeResidualMonitor, EachCablesTensionComesBackFromTheOthersWhenItsGaugeIsFrozen) {
  const Truth t = MakeTruth({0.5, -0.3, 1.5}, 500);
  for (int cable = 0; cable < t.robot.cable_count; ++cable) {
    GaugeReading readings[robot::kMaxCables];
    std::copy(t.readings, t.readings + t.robot.cable_count, readings);
    readings[cable].tension_n = 0.7 * t.readings[cable].tension_n;  // frozen at a tension it had earlier
    GaugeResidualMonitor monitor;
    robot::MassProperties planned = t.body;
    planned.mass_kg = 560;
    const GaugeResidualVerdict v = Hold(monitor, t, readings, planned, 2.0);
    ASSERT_TRUE(monitor.settled());
    EXPECT_NEAR(readings[cable].tension_n - v.error_by_cable_n[cable], t.readings[cable].tension_n, 1e-6) << cable;
    EXPECT_NEAR(v.carried_mass_by_cable_kg[cable], 500.0, 1e-6) << "planned 560 kg, carried 500 kg: " << cable;
    EXPECT_GT(v.limit_by_cable_n[cable], GaugeResidualConfig{}.margin_n) << cable;
  }
}

TEST(GaugeResidualMonitor, AnOffsetGaugeIsNamedWithItsErrorAndOnlyBeyondItsLimit) {
  const Truth t = MakeTruth({-1.0, 0.8, 2.0}, 500);
  for (int cable = 0; cable < t.robot.cable_count; ++cable) {
    GaugeReading readings[robot::kMaxCables];
    std::copy(t.readings, t.readings + t.robot.cable_count, readings);
    readings[cable].tension_n += 150.0;
    GaugeResidualMonitor monitor;
    GaugeResidualVerdict v = Hold(monitor, t, readings, t.body, 2.0);
    EXPECT_EQ(v.suspect_cable, cable);
    EXPECT_NEAR(v.error_n, 150.0, 1e-6);  // one gauge wrong: the estimator's own row gives its error exactly
    // The limit's edge. The limit depends on the readings (the gain tolerance scales with each tension), so
    // the edge is the fixed point of "error = the limit stated at that error": 1 N beyond it named, 1 N within
    // it not.
    const auto verdict_at = [&](double reads_too_little_n) {
      std::copy(t.readings, t.readings + t.robot.cable_count, readings);
      readings[cable].tension_n -= reads_too_little_n;
      GaugeResidualMonitor fresh;
      return Hold(fresh, t, readings, t.body, 2.0);
    };
    double edge_n = v.limit_n;
    for (int k = 0; k < 6; ++k) edge_n = verdict_at(edge_n).limit_n;
    const GaugeResidualVerdict beyond = verdict_at(edge_n + 1.0), within = verdict_at(edge_n - 1.0);
    EXPECT_TRUE(beyond.inconsistent) << "cable " << cable << " edge " << edge_n;
    EXPECT_EQ(beyond.suspect_cable, cable);
    EXPECT_FALSE(within.inconsistent) << "cable " << cable << " edge " << edge_n;
  }
}

TEST(GaugeResidualMonitor, NoMachineWithinItsTolerancesIsNamed) {
  // Every gauge offset, gain and slope offset drawn at once within the envelope's, many times, at several
  // poses and carried masses: none named (the limit is their worst case, plus the margin).
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const Vector3& target : {Vector3(0, 0, 1), Vector3(2.5, 1.5, 2), Vector3(-2.5, -1.5, 2.5)}) {
    const Truth t = MakeTruth(target, 500);
    for (int draw = 0; draw < 200; ++draw) {
      GaugeReading readings[robot::kMaxCables];
      for (int i = 0; i < t.robot.cable_count; ++i) {
        readings[i] = t.readings[i];
        // Extremes are the worst case: half the draws at a corner of the box.
        const double o = draw % 2 ? std::copysign(1.0, unit(rng)) : unit(rng);
        const double gn = draw % 2 ? std::copysign(1.0, unit(rng)) : unit(rng);
        const double so = draw % 2 ? std::copysign(1.0, unit(rng)) : unit(rng);
        readings[i].tension_n = readings[i].tension_n * (1 + 0.01 * gn) + 30.0 * o;
        readings[i].slope_rad += 0.002 * so;
      }
      robot::MassProperties planned = t.body;
      planned.mass_kg = 500 * (1 + 0.2 * unit(rng));
      GaugeResidualConfig no_margin;
      no_margin.margin_n = 0;  // the bound alone must hold
      GaugeResidualMonitor monitor(no_margin);
      const GaugeResidualVerdict v = Hold(monitor, t, readings, planned, 1.2);
      EXPECT_FALSE(v.inconsistent) << "draw " << draw << " cable " << v.suspect_cable << " error " << v.error_n
                                   << " limit " << v.limit_n;
    }
  }
}

TEST(GaugeResidualMonitor, TwoWrongGaugesAreAnInconsistencyThatNamesNoSingleGauge) {
  const Truth t = MakeTruth({0.5, 0.5, 1.5}, 500);
  GaugeReading readings[robot::kMaxCables];
  std::copy(t.readings, t.readings + t.robot.cable_count, readings);
  readings[0].tension_n += 400;
  readings[4].tension_n -= 400;
  GaugeResidualMonitor monitor;
  const GaugeResidualVerdict v = Hold(monitor, t, readings, t.body, 2.0);
  EXPECT_TRUE(v.inconsistent);
  EXPECT_EQ(v.suspect_cable, -1);
  // 400 N on each of two gauges: no tolerated errors make that (their norm is below the unexplained part).
  EXPECT_GT(v.unexplained_n, v.tolerated_misfit_n);
  EXPECT_LE(v.unexplained_n, 400 * std::sqrt(2.0) + 1e-6);  // the least-norm errors that make it: at most these
}

TEST(GaugeResidualMonitor, NamesNothingUntilTheFilterHasSettledAndAfterAReset) {
  const Truth t = MakeTruth({0, 0, 1}, 500);
  GaugeReading readings[robot::kMaxCables];
  std::copy(t.readings, t.readings + t.robot.cable_count, readings);
  readings[2].tension_n += 1000;
  GaugeResidualMonitor monitor;  // time constant 1 s: 250 exchanges
  GaugeResidualVerdict v;
  for (int k = 0; k < 250; ++k) ASSERT_TRUE(monitor.Update(t.robot, t.eq.pose, t.body, PlannedMotion{}, readings, &v));
  EXPECT_FALSE(v.inconsistent);
  ASSERT_TRUE(monitor.Update(t.robot, t.eq.pose, t.body, PlannedMotion{}, readings, &v));
  EXPECT_TRUE(v.inconsistent);
  EXPECT_EQ(v.suspect_cable, 2);
  monitor.Reset();
  ASSERT_TRUE(monitor.Update(t.robot, t.eq.pose, t.body, PlannedMotion{}, readings, &v));
  EXPECT_FALSE(v.inconsistent);
}

TEST(GaugeResidualMonitor, ADriftIsNamedOnceItHasDriftedBeyondTheLimit) {
  // 10 N/s, the envelope's fastest drift, from t = 0 on cable 6: named when the low-passed error (which lags a
  // ramp by its time constant) passes the limit, not before.
  const Truth t = MakeTruth({1.0, 1.0, 1.5}, 500);
  GaugeReading readings[robot::kMaxCables];
  std::copy(t.readings, t.readings + t.robot.cable_count, readings);
  GaugeResidualMonitor monitor;
  GaugeResidualVerdict v;
  double named_at_s = -1;
  for (int k = 1; k <= 60 * 250 && named_at_s < 0; ++k) {
    readings[5].tension_n = t.readings[5].tension_n + 10.0 * k * 0.004;
    ASSERT_TRUE(monitor.Update(t.robot, t.eq.pose, t.body, PlannedMotion{}, readings, &v));
    if (v.inconsistent) named_at_s = k * 0.004;
  }
  ASSERT_GT(named_at_s, 0) << "not named within 60 s; limit " << v.limit_n;
  EXPECT_EQ(v.suspect_cable, 5);
  // A first-order filter lags a ramp by its time constant (1 s): the crossing is at limit / rate + 1 s.
  EXPECT_NEAR(named_at_s, v.limit_n / 10.0 + 1.0, 0.05) << "limit " << v.limit_n;
}

}  // namespace
}  // namespace cdpr::coordinator
