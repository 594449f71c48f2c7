// A user's time-stamped 6-DOF trajectory (trajectory_csv) played on CoGiRo, and refused whole before the run
// when it leaves the feasible workspace or the speed limits, with the offending rows named.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "sim/scenario.h"
#include "sim/simulation.h"

namespace cdpr::sim {
namespace {

std::string TestScenario(const std::string& name) { return std::string(CDPR_SIM_TEST_SCENARIO_DIR) + "/" + name; }

// The short test trajectory (scripts/example_pose_trajectory.py 15 0.25 0.3): the platform rolls, pitches and
// yaws by 10 degrees while moving. A planner that ignored the orientation would be 10 degrees off.
Summary RunShortOrientation(PlatformModel platform) {
  Scenario s;
  std::string error;
  EXPECT_TRUE(LoadScenario(TestScenario("short-orientation.json"), &s, &error)) << error;
  EXPECT_EQ(s.poses.size(), 61u);
  s.platform = platform;
  RunOptions o;
  o.bus_uri = "inproc:pose-trajectory";
  Summary sum;
  EXPECT_EQ(RunSimulation(s, o, &sum), 0) << sum.error;
  EXPECT_TRUE(sum.completed);
  EXPECT_TRUE(sum.has_orientation);
  EXPECT_GT(sum.orientation_max_deg, 0.0);
  EXPECT_NEAR(sum.simulated_s, 0.5 + 15.0 + 1.0, 0.5);  // holds + rows (+ the start handshake)
  return sum;
}

// Without platform dynamics the orientation follows within 0.1 degree (1.7 mm at 1 m from the centre, the
// size of the position error allowed elsewhere).
TEST(PoseTrajectoryRun, FollowsPositionAndOrientationQuasiStatically) {
  const Summary sum = RunShortOrientation(PlatformModel::kQuasiStatic);
  EXPECT_LT(sum.orientation_max_deg, 0.1);
  EXPECT_LT(sum.tracking_max_mm, 1.0);
  EXPECT_LT(sum.final_dx_mm, 0.5);
}

// The dynamic platform adds what the coordinator does not plan, the plant's damping (2000 N m s against an
// angular rate of ~0.3 rad/s here: ~600 N m); measured feedback keeps the orientation within 1 degree (0.32
// degree measured; planned feedback: 0.84).
TEST(PoseTrajectoryRun, FollowsPositionAndOrientationOnTheDynamicPlatform) {
  const Summary sum = RunShortOrientation(PlatformModel::kDynamic);
  EXPECT_LT(sum.orientation_max_deg, 1.0);
  EXPECT_LT(sum.tracking_max_mm, 5.0);
  EXPECT_LT(sum.final_dx_mm, 0.5);
}

std::string WriteCsv(const std::string& name, const std::string& text) {
  std::string path = std::string(::testing::TempDir()) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

Summary RunCsv(const std::string& csv_path, int* rc) {
  Scenario s;
  std::string error;
  EXPECT_TRUE(LoadScenario(TestScenario("short-orientation.json"), &s, &error)) << error;
  EXPECT_TRUE(coordinator::LoadPoseCsv(csv_path, &s.poses, &error)) << error;
  s.trajectory_csv = csv_path;
  RunOptions o;
  o.bus_uri = "inproc:pose-trajectory-bad";
  Summary sum;
  *rc = RunSimulation(s, o, &sum);
  return sum;
}

TEST(PoseTrajectoryRun, RefusesAPoseOutsideTheFeasibleWorkspaceNamingTheRow) {
  // Up to 4.5 m, 0.9 m below the exit points: no tension distribution within [100, 5000] N holds 500 kg there.
  const std::string path = WriteCsv("too_high.csv",
                                    "t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg\n"
                                    "0,0,0,1,0,0,0\n30,0,0,4.5,0,0,0\n60,0,0,1,0,0,0\n");
  int rc = 0;
  const Summary sum = RunCsv(path, &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(sum.simulated_s, 0.0);  // refused before anything moved
  EXPECT_EQ(sum.error.rfind("trajectory_csv '" + path + "': ", 0), 0u) << sum.error;
  EXPECT_NE(sum.error.find("infeasible samples: after line 2 (t = "), std::string::npos) << sum.error;
  EXPECT_NE(sum.error.find("tension distribution: infeasible"), std::string::npos) << sum.error;
}

TEST(PoseTrajectoryRun, RefusesASpeedAboveTheLimitNamingTheRow) {
  // 4 m in 10 s from rest to rest: the clamped spline through two rows is the cubic d (3 v^2 - 2 v^3), whose
  // speed peaks at 1.5 d / T = 0.6 m/s > 0.5 m/s while its acceleration, at most 6 d / T^2 = 0.24 m/s^2,
  // stays within the limit.
  const std::string path = WriteCsv("too_fast.csv",
                                    "t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg\n"
                                    "0,-2,0,1,0,0,0\n10,2,0,1,0,0,0\n");
  int rc = 0;
  const Summary sum = RunCsv(path, &rc);
  EXPECT_EQ(rc, 2);
  EXPECT_NE(sum.error.find("after line 2 (t = "), std::string::npos) << sum.error;
  EXPECT_NE(sum.error.find("m/s > velocity_max_m_per_s 0.5"), std::string::npos) << sum.error;
  EXPECT_EQ(sum.error.find("acceleration"), std::string::npos) << sum.error;
}

TEST(PoseTrajectoryRun, ABadFileInAScenarioIsNamedWithItsLine) {
  const std::string csv = WriteCsv("bad_rows.csv",
                                   "t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg\n"
                                   "0,0,0,1,0,0,0\n1,0,0,1,0,abc,0\n");
  const std::string json = WriteCsv("bad_rows.json", "{\"name\": \"bad\", \"trajectory_csv\": \"" + csv + "\"}");
  Scenario s;
  std::string error;
  EXPECT_FALSE(LoadScenario(json, &s, &error));
  EXPECT_EQ(error, "scenario: trajectory_csv: " + csv + ":3: column pitch_deg: 'abc' is not a finite number");
}

}  // namespace
}  // namespace cdpr::sim
