// The whole-trajectory check on CoGiRo (host_sim/data/cogiro.json) and the camera robot: the frame's box, the
// winches' cable speed and acceleration, each named at its first failing sample.
#include "coordinator/trajectory_check.h"

#include <gtest/gtest.h>

#include <cmath>

#include "robot/robot_model.h"

namespace cdpr::coordinator {
namespace {

robot::RobotModel Load(const char* file) {
  robot::RobotModel m;
  std::string error;
  EXPECT_EQ(robot::LoadRobotModel(robot::SharedDataPath(file), &m, &error), robot::Status::kOk) << error;
  return m;
}

struct Checked {
  std::vector<TrajectoryProblem> problems;
  std::string text;
  // The first problem of `kind` (a default one if none).
  TrajectoryProblem First(const std::string& kind) const {
    for (const TrajectoryProblem& p : problems)
      if (p.kind == kind) return p;
    return TrajectoryProblem{};
  }
};

// CoGiRo carrying `mass_kg` (210 kg: Table I) along `waypoints`, checked every 10 ms against the firmware's
// default winch limits (2 m/s, 5 m/s^2).
Checked CheckCogiro(const std::vector<Vector3>& waypoints, double v_max = 0.5, double a_max = 0.5,
                    double mass_kg = 210) {
  const robot::RobotModel robot = Load("cogiro.json");
  robot::MassProperties body = robot.platform;
  body.mass_kg = mass_kg;
  const SetpointPlanner planner(robot, body, LengthModel::kOrder3);
  ProfileLimits limits;
  limits.velocity_max_m_per_s = v_max;
  limits.acceleration_max_m_per_s2 = a_max;
  Trajectory trajectory;
  std::string error;
  EXPECT_TRUE(trajectory.Build(waypoints, limits, 0.0, 0.5, 0.5, &error)) << error;
  Checked c;
  c.problems = CheckTrajectory(trajectory, planner, limits, 0.01, false, WinchLimits{2.0, 5.0});
  c.text = DescribeProblems(c.problems, 8);
  return c;
}

// cogiro-trajectory's waypoints with its 500 kg.
TEST(TrajectoryCheck, TheMainScenarioPasses) {
  const Checked c = CheckCogiro(
      {{0.0, 0.0, 1.0}, {2.5, 1.5, 2.0}, {-2.5, 1.5, 1.5}, {-2.5, -1.5, 2.5}, {0.0, 0.0, 1.0}}, 0.5, 0.5, 500);
  EXPECT_TRUE(c.problems.empty()) << c.text;
}

TEST(TrajectoryCheck, AWaypointOutsideTheFrameInXIsNamed) {
  const Checked c = CheckCogiro({{0.0, 0.0, 1.0}, {20.0, 0.0, 1.0}});
  const TrajectoryProblem p = c.First("frame");
  EXPECT_EQ(p.leg, 1);
  EXPECT_EQ(p.what,
            "attachment point B1 x = 7.5222 m is outside the frame (the exit points' x from -7.459 to 7.521 m)");
  EXPECT_EQ(c.text,
            "2867 infeasible samples: t = 13.540 s (leg 1: waypoint 0 -> 1): tension distribution: infeasible: no tbx "
            "in [100, 5000] N balances the wrench; the least-violating point exceeds cable 1 lower bound by "
            "0.499331494 N, cable 2 lower bound by 0.499331494 N, cable 3 lower bound by 0.499331494 N; t = 15.070 s "
            "(leg 1: waypoint 0 -> 1): attachment point B1 x = 7.5222 m is outside the frame (the exit points' x from "
            "-7.459 to 7.521 m) (worst t = 41.700 s (leg 1: waypoint 0 -> 1): Pc x = 20.0000 m is outside the frame "
            "(the exit points' x from -7.459 to 7.521 m))");
}

TEST(TrajectoryCheck, AWaypointBelowTheFloorIsNamed) {
  const Checked c = CheckCogiro({{0.0, 0.0, 1.0}, {0.0, 0.0, -10.0}});
  const TrajectoryProblem p = c.First("frame");
  EXPECT_EQ(p.what, "Pc z = -0.0050 m is below the floor z = 0 (the robot file puts its base frame on the ground)");
  EXPECT_EQ(c.text,
            "2110 infeasible samples: t = 3.110 s (leg 1: waypoint 0 -> 1): Pc z = -0.0050 m is below the floor z = 0 "
            "(the robot file puts its base frame on the ground) (worst t = 23.700 s (leg 1: waypoint 0 -> 1): Pc z = "
            "-10.0000 m is below the floor z = 0 (the robot file puts its base frame on the ground))");
}

TEST(TrajectoryCheck, AWaypointAboveTheCeilingIsNamedByTheAttachmentPointThatLeavesFirst) {
  const Checked c = CheckCogiro({{0.0, 0.0, 1.0}, {0.0, 0.0, 6.0}});
  const TrajectoryProblem p = c.First("frame");
  EXPECT_EQ(p.what, "attachment point B4 z = 5.4206 m is above the ceiling z = 5.420 m (the highest exit point)");
  EXPECT_EQ(c.text,
            "376 infeasible samples: t = 8.450 s (leg 1: waypoint 0 -> 1): tension distribution: infeasible: no tbx in "
            "[100, 5000] N balances the wrench; the least-violating point exceeds cable 2 upper bound by 5.3369007 N, "
            "cable 3 upper bound by 5.33690071 N, cable 5 upper bound by 5.33690071 N; t = 8.470 s (leg 1: waypoint 0 "
            "-> 1): attachment point B4 z = 5.4206 m is above the ceiling z = 5.420 m (the highest exit point) (worst "
            "t = 9.940 s (leg 1: waypoint 0 -> 1): attachment point B2 z = 6.1536 m is above the ceiling z = 5.420 m "
            "(the highest exit point))");
}

TEST(TrajectoryCheck, ATooFastDiagonalNamesTheCableSpeed) {
  const Checked c = CheckCogiro({{-2.0, -1.5, 1.0}, {2.0, 1.5, 2.0}}, 3.0, 2.0);
  const TrajectoryProblem p = c.First("cable speed");
  EXPECT_EQ(p.cable, 6);
  EXPECT_EQ(p.what, "cable 6 speed 2.003 m/s > winch limit 2.00 m/s");
  EXPECT_EQ(c.text,
            "118 infeasible samples: t = 1.610 s (leg 1: waypoint 0 -> 1): cable 6 speed 2.003 m/s > winch limit 2.00 "
            "m/s (worst t = 2.240 s (leg 1: waypoint 0 -> 1): cable 1 speed 2.435 m/s > winch limit 2.00 m/s)");
}

TEST(TrajectoryCheck, AHardAccelerationNamesTheCableAcceleration) {
  const Checked c = CheckCogiro({{0.0, 0.0, 1.0}, {3.0, 0.0, 1.0}}, 1.5, 8.0);
  const TrajectoryProblem p = c.First("cable acceleration");
  EXPECT_EQ(p.cable, 1);
  EXPECT_EQ(p.what, "cable 1 acceleration 5.125 m/s^2 > winch limit 5.00 m/s^2");
  EXPECT_EQ(c.text,
            "16 infeasible samples: t = 0.670 s (leg 1: waypoint 0 -> 1): cable 1 acceleration 5.125 m/s^2 > winch "
            "limit 5.00 m/s^2 (worst t = 2.690 s (leg 1: waypoint 0 -> 1): cable 1 acceleration 6.286 m/s^2 > winch "
            "limit 5.00 m/s^2)");
}

// A waypoint 1 mm inside the frame's largest x (by B1, as above) is not refused for the frame (the tension
// distribution may still fail that close to the edge); 1 mm outside, it is, at the end of its leg.
TEST(TrajectoryCheck, AWaypointJustInsideTheFrameIsNotRefusedForItAndOneJustOutsideIs) {
  const Checked inside = CheckCogiro({{0.0, 0.0, 1.0}, {7.5208 - 0.5372 - 0.001, 0.0, 1.0}});
  EXPECT_EQ(inside.First("frame").kind, "") << inside.text;
  const Checked outside = CheckCogiro({{0.0, 0.0, 1.0}, {7.5208 - 0.5372 + 0.001, 0.0, 1.0}});
  const TrajectoryProblem p = outside.First("frame");
  EXPECT_EQ(p.leg, 1);
  EXPECT_EQ(p.what,
            "attachment point B1 x = 7.5209 m is outside the frame (the exit points' x from -7.459 to 7.521 m)");
}

// CoGiRo on a pose CSV diagonal (-3, -2, 1) -> (3, 2, 2) m of P turning 10 deg in yaw in 5 s and back (2.1
// m/s at its fastest): a cable passes the winches' 2 m/s, named with the row it follows.
TEST(TrajectoryCheck, AFastPoseDiagonalNamesTheCableSpeedAndTheRow) {
  const robot::RobotModel robot = Load("cogiro.json");
  robot::MassProperties body = robot.platform;
  body.mass_kg = 500;
  const SetpointPlanner planner(robot, body, LengthModel::kOrder3);
  const double yaw = 10 * M_PI / 180;
  const std::vector<PoseSample> poses = {
      {0, {-3, -2, 1}, {0, 0, 0}, 2}, {5, {3, 2, 2}, {0, 0, yaw}, 3}, {10, {-3, -2, 1}, {0, 0, 0}, 4}};
  Trajectory trajectory;
  std::string error;
  ASSERT_TRUE(trajectory.BuildFromPoses(poses, body.center_of_mass_m, 0.5, 0.5, &error)) << error;
  ProfileLimits limits;
  limits.velocity_max_m_per_s = 3;
  limits.acceleration_max_m_per_s2 = 3;
  const std::vector<TrajectoryProblem> problems =
      CheckTrajectory(trajectory, planner, limits, 0.01, false, WinchLimits{2.0, 5.0});
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems.front().kind, "cable speed");
  EXPECT_EQ(problems.front().line, 2);
  EXPECT_EQ(DescribeProblems(problems, 8),
            "278 infeasible samples: after line 2 (t = 2.280 s): cable 6 speed 2.001 m/s > winch limit 2.00 m/s "
            "(worst after line 2 (t = 3.430 s): cable 6 speed 2.097 m/s > winch limit 2.00 m/s)");
}

// The box's faces are where the exit points say, to the millimetre: Pc of the camera robot (a point mass,
// exit points x in [0, 100] m), CoGiRo's attachment point B1 (x = Pc.x + 0.034 + 0.5032 m at rest
// orientation) against the largest exit x 7.5208 m, and Pc against CoGiRo's floor.
TEST(TrajectoryCheck, TheFrameEdgeIsWhereTheExitPointsAre) {
  const robot::RobotModel camera = Load("camera_robot.json");
  const Matrix3 level = Matrix3::Identity();
  EXPECT_EQ(OutsideFrame(camera, {99.999, 45, 10}, level, Vector3::Zero()), "");
  EXPECT_EQ(OutsideFrame(camera, {100.001, 45, 10}, level, Vector3::Zero()),
            "Pc x = 100.0010 m is outside the frame (the exit points' x from 0.000 to 100.000 m)");
  const robot::RobotModel cogiro = Load("cogiro.json");
  const Vector3 c = cogiro.platform.center_of_mass_m;
  EXPECT_EQ(OutsideFrame(cogiro, {7.5208 - 0.5372 - 0.001, 0, 1}, level, c), "");
  EXPECT_EQ(OutsideFrame(cogiro, {7.5208 - 0.5372 + 0.001, 0, 1}, level, c),
            "attachment point B1 x = 7.5218 m is outside the frame (the exit points' x from -7.459 to 7.521 m)");
  EXPECT_EQ(OutsideFrame(cogiro, {0, 0, 0.001}, level, c), "");
  EXPECT_EQ(OutsideFrame(cogiro, {0, 0, -0.001}, level, c),
            "Pc z = -0.0010 m is below the floor z = 0 (the robot file puts its base frame on the ground)");
}

}  // namespace
}  // namespace cdpr::coordinator
