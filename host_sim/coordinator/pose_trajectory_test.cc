// The user's pose trajectories: the CSV reader's errors, the clamped spline against a cubic it must reproduce
// exactly, and Pc = P + R c along the played trajectory.
#include <gtest/gtest.h>

#include <cmath>

#include "coordinator/cubic_spline.h"
#include "coordinator/pose_csv.h"
#include "coordinator/trajectory.h"
#include "robot/pose.h"

namespace cdpr::coordinator {
namespace {

// y = 3 t^2 - 2 t^3 has y'(0) = y'(1) = 0, so the clamped spline through any of its samples on [0, 1] is
// exactly it: value, slope 6 t - 6 t^2 and curvature 6 - 12 t everywhere.
TEST(ClampedCubicSpline, ReproducesACubicThatIsAtRestAtBothEnds) {
  const std::vector<double> t{0.0, 0.25, 0.5, 0.8, 1.0};
  std::vector<double> y;
  y.reserve(t.size());
  for (double ti : t) y.push_back(3 * ti * ti - 2 * ti * ti * ti);
  ClampedCubicSpline s;
  s.Build(t, y);
  for (double u : {0.1, 0.37, 0.5, 0.9}) {
    EXPECT_NEAR(s.Value(u), 3 * u * u - 2 * u * u * u, 1e-14) << u;
    EXPECT_NEAR(s.Slope(u), 6 * u - 6 * u * u, 1e-13) << u;
    EXPECT_NEAR(s.Curvature(u), 6 - 12 * u, 1e-12) << u;
  }
  EXPECT_DOUBLE_EQ(s.Value(-1.0), 0.0);  // held before and after
  EXPECT_DOUBLE_EQ(s.Value(2.0), 1.0);
  EXPECT_EQ(s.Slope(2.0), 0.0);
}

TEST(ClampedCubicSpline, TwoPointsGiveTheCubicFromRestToRest) {
  ClampedCubicSpline s;
  s.Build({0.0, 2.0}, {1.0, 3.0});
  // 1 + 2 (3 v^2 - 2 v^3) with v = t / 2.
  EXPECT_NEAR(s.Value(0.5), 1 + 2 * (3 * 0.0625 - 2 * 0.015625), 1e-14);
  EXPECT_NEAR(s.Slope(1.0), 1.5, 1e-14);  // 2 * (6 v - 6 v^2) / 2 at v = 0.5
}

std::string Error(const std::string& text) {
  std::vector<PoseSample> poses;
  std::string error;
  EXPECT_FALSE(ParsePoseCsv(text, "traj.csv", &poses, &error));
  return error;
}

TEST(PoseCsv, ReadsColumnsInAnyOrderWithTheirUnits) {
  std::vector<PoseSample> poses;
  std::string error;
  ASSERT_TRUE(
      ParsePoseCsv("# a comment\n"
                   "yaw_rad, t_s, x_mm, y_m, z_m, roll_deg, pitch_deg\n"
                   "0.1, 0, 1000, 2, 3, 90, 0\n"
                   "\n"
                   "-0.2, 0.5, -500, 0, 1, 0, -45\n",
                   "traj.csv", &poses, &error))
      << error;
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].line, 3);
  EXPECT_EQ(poses[1].line, 5);
  EXPECT_DOUBLE_EQ(poses[0].position_m.x(), 1.0);
  EXPECT_DOUBLE_EQ(poses[1].position_m.x(), -0.5);
  EXPECT_DOUBLE_EQ(poses[0].xyz_euler_rad.x(), M_PI / 2);
  EXPECT_DOUBLE_EQ(poses[1].xyz_euler_rad.y(), -M_PI / 4);
  EXPECT_DOUBLE_EQ(poses[1].xyz_euler_rad.z(), -0.2);
  EXPECT_DOUBLE_EQ(poses[1].time_s, 0.5);
}

constexpr const char* kHeader = "t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg\n";

TEST(PoseCsv, NamesTheLineAndTheValueOfEveryBadInput) {
  EXPECT_EQ(Error(""), "traj.csv:1: no header line (t_s, x_m, y_m, z_m, roll_deg, pitch_deg, yaw_deg)");
  EXPECT_EQ(Error("t_s,x_m,y_m,z_m,roll_deg,pitch_deg\n0,0,0,0,0,0\n"),
            "traj.csv:1: no column for yaw (yaw_deg or yaw_rad) in the header 't_s,x_m,y_m,z_m,roll_deg,pitch_deg'");
  EXPECT_NE(Error("t_s,x_m,y_m,z_m,roll_deg,pitch_deg,yaw_deg,speed\n").find("traj.csv:1: unknown column 'speed'"),
            std::string::npos);
  EXPECT_EQ(Error("t_s,x_m,x_mm,y_m,z_m,roll_deg,pitch_deg,yaw_deg\n"), "traj.csv:1: two columns for x");
  EXPECT_EQ(Error(std::string(kHeader) + "0,0,0,0,0,0,0\n1,0,nan,0,0,0,0\n"),
            "traj.csv:3: column y_m: 'nan' is not a finite number");
  EXPECT_EQ(Error(std::string(kHeader) + "0,0,0,0,0,0,0\n1,0,0,0,0,1e999,0\n"),
            "traj.csv:3: column pitch_deg: '1e999' is not a finite number");
  EXPECT_EQ(Error(std::string(kHeader) + "0,0,0,0,0,0,0\n1,0,0,,0,0,0\n"),
            "traj.csv:3: column z_m: '' is not a finite number");
  EXPECT_EQ(Error(std::string(kHeader) + "0,0,0,0,0,0,0\n1,0,0,0,0,0\n"), "traj.csv:3: 6 fields, the header has 7");
  EXPECT_EQ(Error(std::string(kHeader) + "0,0,0,0,0,0,0\n2,0,0,0,0,0,0\n2,0,0,0,0,0,0\n"),
            "traj.csv:4: t = 2 s is not after the previous row's (line 3)");
  EXPECT_EQ(Error(std::string(kHeader) + "0,0,0,0,0,0,0\n-1,0,0,0,0,0,0\n"), "traj.csv:3: t = -1 s is negative");
  EXPECT_EQ(Error(std::string(kHeader) + "0,0,0,0,0,0,0\n"),
            "traj.csv:3: a trajectory needs at least two rows, this file has 1");
}

TEST(PoseCsv, RefusesHexadecimalNumbersNamingTheLineAndColumn) {
  EXPECT_EQ(Error(std::string(kHeader) + "0,0,0,0,0,0,0\n0x1p3,0,0,0,0,0,0\n"),
            "traj.csv:3: column t_s: '0x1p3' is hexadecimal; write it in decimal");
  EXPECT_EQ(Error(std::string(kHeader) + "0,0,0,0,0,0,0\n1,0,0,0,0,0,0X1\n"),
            "traj.csv:3: column yaw_deg: '0X1' is hexadecimal; write it in decimal");
  EXPECT_EQ(Error(std::string(kHeader) + "0,0,0,0,0,0,0\n1,0,0,0,inf,0,0\n"),
            "traj.csv:3: column roll_deg: 'inf' is not a finite number");
}

TEST(PoseCsv, NamesAFileItCannotRead) {
  std::vector<PoseSample> poses;
  std::string error;
  EXPECT_FALSE(LoadPoseCsv("/nonexistent/traj.csv", &poses, &error));
  EXPECT_EQ(error, "cannot read the trajectory file '/nonexistent/traj.csv'");
}

PoseSample Pose(double t, const Vector3& p, const Vector3& euler_deg, int line) {
  PoseSample s;
  s.time_s = t;
  s.position_m = p;
  s.xyz_euler_rad = euler_deg * (M_PI / 180);
  s.line = line;
  return s;
}

TEST(PoseTrajectory, PlaysTheRowsAsPcWithTheirOrientation) {
  const Vector3 c(-0.034, -0.013, 0.264);  // CoGiRo's centre of mass in the platform frame (cogiro.json)
  const std::vector<PoseSample> poses{Pose(10, Vector3(0, 0, 1), Vector3(0, 0, 0), 2),
                                      Pose(12, Vector3(0.5, 0, 1), Vector3(10, -5, 0), 3),
                                      Pose(15, Vector3(0.5, 0.3, 1.2), Vector3(0, 0, 10), 4)};
  Trajectory tr;
  std::string error;
  ASSERT_TRUE(tr.BuildFromPoses(poses, c, 0.5, 1.0, &error)) << error;
  EXPECT_TRUE(tr.has_orientation());
  EXPECT_DOUBLE_EQ(tr.duration_s(), 0.5 + 5 + 1.0);  // rows from t = 10 s: played from 0 + start hold
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double t = 0.5 + poses[i].time_s - 10;
    const TrajectorySample s = tr.Sample(t);
    const Matrix3 r = robot::RotationFromXyzEuler(poses[i].xyz_euler_rad);
    EXPECT_LT((s.position_m - (poses[i].position_m + r * c)).norm(), 1e-12) << i;
    EXPECT_LT((s.rotation - r).norm(), 1e-12) << i;
    EXPECT_LT((s.xyz_euler_rad - poses[i].xyz_euler_rad).norm(), 1e-12) << i;
  }
  EXPECT_LT(tr.Sample(0.0).velocity_m_per_s.norm(), 1e-9);  // at rest in the start hold ...
  EXPECT_LT(tr.Sample(0.5).velocity_m_per_s.norm(), 1e-5);  // ... and as the first row starts (slope 0)
  EXPECT_LT(tr.Sample(5.5).velocity_m_per_s.norm(), 1e-5);
  EXPECT_LT(tr.Sample(6.2).velocity_m_per_s.norm(), 1e-9);
  EXPECT_EQ(tr.Sample(0.5 + 1.0).segment, 0);
  EXPECT_EQ(tr.Sample(0.5 + 2.5).segment, 1);
  EXPECT_EQ(tr.PoseLine(1), 3);
}

// x(t) = 3 t^2 - 2 t^3 sampled on [0, 1] with c = 0 and no rotation: the velocity and acceleration of Pc are
// the cubic's, 6 t - 6 t^2 and 6 - 12 t.
TEST(PoseTrajectory, VelocityAndAccelerationOfACubicMotion) {
  std::vector<PoseSample> poses;
  for (int i = 0; i <= 4; ++i) {
    const double t = 0.25 * i;
    poses.push_back(Pose(t, Vector3(3 * t * t - 2 * t * t * t, 0, 2), Vector3::Zero(), i + 2));
  }
  Trajectory tr;
  std::string error;
  ASSERT_TRUE(tr.BuildFromPoses(poses, Vector3::Zero(), 0.0, 0.0, &error)) << error;
  for (double t : {0.2, 0.5, 0.7}) {
    const TrajectorySample s = tr.Sample(t);
    EXPECT_NEAR(s.velocity_m_per_s.x(), 6 * t - 6 * t * t, 1e-8) << t;
    EXPECT_NEAR(s.acceleration_m_per_s2.x(), 6 - 12 * t, 1e-6) << t;
    EXPECT_NEAR(s.velocity_m_per_s.z(), 0.0, 1e-12);
  }
}

TEST(PoseTrajectory, RefusesTooFewPosesAndTimeThatDoesNotIncrease) {
  Trajectory tr;
  std::string error;
  EXPECT_FALSE(tr.BuildFromPoses({Pose(0, Vector3::Zero(), Vector3::Zero(), 2)}, Vector3::Zero(), 0, 0, &error));
  EXPECT_EQ(error, "trajectory: 1 poses, at least 2 needed");
  EXPECT_FALSE(
      tr.BuildFromPoses({Pose(1, Vector3::Zero(), Vector3::Zero(), 2), Pose(1, Vector3::Zero(), Vector3::Zero(), 3)},
                        Vector3::Zero(), 0, 0, &error));
  EXPECT_EQ(error, "trajectory: time at line 3 does not increase");
}

}  // namespace
}  // namespace cdpr::coordinator
