#include "robot/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cdpr::robot {
namespace {

RobotModel Cogiro() {
  RobotModel m;
  std::string error;
  EXPECT_EQ(LoadRobotModel(SharedDataPath("cogiro.json"), &m, &error), Status::kOk) << error;
  return m;
}

TEST(Pose, XyzEulerIsRxRyRz) {
  const double a = 0.3, b = -0.2, c = 0.7;
  const Matrix3 rx = (Matrix3() << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)).finished();
  const Matrix3 ry = (Matrix3() << std::cos(b), 0, std::sin(b), 0, 1, 0, -std::sin(b), 0, std::cos(b)).finished();
  const Matrix3 rz = (Matrix3() << std::cos(c), -std::sin(c), 0, std::sin(c), std::cos(c), 0, 0, 0, 1).finished();
  EXPECT_TRUE(RotationFromXyzEuler(Vector3(a, b, c)).isApprox(rx * ry * rz, 1e-15));
  EXPECT_TRUE(XyzEulerFromRotation(rx * ry * rz).isApprox(Vector3(a, b, c), 1e-14));
}

TEST(InverseKinematics, IdentityPoseGivesPlaneCoordinates) {
  const RobotModel m = Cogiro();
  const Pose pose{Vector3(0.5, -1.0, 1.2), Matrix3::Identity()};
  CableGeometries g;
  ASSERT_EQ(InverseKinematics(m, pose, &g), Status::kOk);
  ASSERT_EQ(g.count, 8);
  for (int i = 0; i < 8; ++i) {
    const double dx = 0.5 + m.attachment_point(i).x() - m.exit_point(i).x();
    const double dy = -1.0 + m.attachment_point(i).y() - m.exit_point(i).y();
    const double dz = 1.2 + m.attachment_point(i).z() - m.exit_point(i).z();
    EXPECT_DOUBLE_EQ(g[i].span_m, std::sqrt(dx * dx + dy * dy));
    EXPECT_DOUBLE_EQ(g[i].height_m, dz);
    EXPECT_LT(g[i].height_m, 0);  // every CoGiRo cable comes down to the platform here
    EXPECT_DOUBLE_EQ(g[i].chord_m, std::sqrt(dx * dx + dy * dy + dz * dz));
    EXPECT_DOUBLE_EQ(g[i].azimuth_rad, std::atan2(dy, dx));
    EXPECT_NEAR(g[i].horizontal_direction.x(), std::cos(g[i].azimuth_rad), 1e-15);
    EXPECT_NEAR(g[i].horizontal_direction.y(), std::sin(g[i].azimuth_rad), 1e-15);
  }
}

TEST(InverseKinematics, RotationMovesAttachmentPoints) {
  const RobotModel m = Cogiro();
  // A quarter turn about z maps platform (x, y, z) to world (-y, x, z).
  const Pose pose{Vector3(1, 2, 3), RotationFromXyzEuler(Vector3(0, 0, M_PI / 2))};
  CableGeometries g;
  ASSERT_EQ(InverseKinematics(m, pose, &g), Status::kOk);
  for (int i = 0; i < 8; ++i) {
    const Vector3 b = m.attachment_point(i);
    EXPECT_TRUE(g[i].attachment_world_m.isApprox(Vector3(1 - b.y(), 2 + b.x(), 3 + b.z()), 1e-14));
    EXPECT_TRUE(g[i].attachment_offset_m.isApprox(Vector3(-b.y(), b.x(), b.z()), 1e-14));
  }
}

TEST(InverseKinematics, PointMassIgnoresOrientationAndFlagsVerticalCables) {
  RobotModel m;
  std::string error;
  ASSERT_EQ(LoadRobotModel(SharedDataPath("camera_robot.json"), &m, &error), Status::kOk) << error;
  CableGeometries g;
  ASSERT_EQ(InverseKinematics(m, Pose{Vector3(25, 25, 5), Matrix3::Zero()}, &g), Status::kOk);
  EXPECT_DOUBLE_EQ(g[0].span_m, std::sqrt(2.0) * 25);
  EXPECT_DOUBLE_EQ(g[0].height_m, 5.0 - 23.0);
  EXPECT_EQ(InverseKinematics(m, Pose{m.exit_point(1) - Vector3(0, 0, 10), Matrix3::Identity()}, &g),
            Status::kVerticalCable);
  EXPECT_EQ(g[1].span_m, 0.0);
  EXPECT_EQ(InverseKinematics(m, Pose{Vector3(NAN, 0, 0), Matrix3::Identity()}, &g), Status::kBadPose);
}

TEST(InverseKinematics, RejectsNonRotation) {
  const RobotModel m = Cogiro();
  CableGeometries g;
  EXPECT_EQ(InverseKinematics(m, Pose{Vector3::Zero(), 2 * Matrix3::Identity()}, &g), Status::kBadPose);
}

}  // namespace
}  // namespace cdpr::robot
