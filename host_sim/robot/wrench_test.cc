#include "robot/wrench.h"

#include <gtest/gtest.h>

#include <cmath>

namespace cdpr::robot {
namespace {

TEST(Wrench, SymmetricPointMassBalancesWithEqualTensions) {
  RobotModel m;
  std::string error;
  ASSERT_EQ(LoadRobotModel(SharedDataPath("camera_robot.json"), &m, &error), Status::kOk) << error;
  // The centre of the 100 m x 90 m rectangle: four equal cables, each carrying a quarter of the weight.
  const Pose pose{Vector3(50, 45, 3), Matrix3::Identity()};
  CableGeometries g;
  ASSERT_EQ(InverseKinematics(m, pose, &g), Status::kOk);
  const double sin_elevation = 20.0 / std::sqrt(50.0 * 50 + 45 * 45 + 20 * 20);
  const double t = m.platform.mass_kg * m.gravity_m_per_s2 / (4 * sin_elevation);
  CableVector tensions = CableVector::Constant(4, t);
  EXPECT_LT(WrenchResidualMassless(m, pose, g, m.platform, tensions).norm(), 1e-10);
  tensions(0) *= 1.01;
  EXPECT_GT(WrenchResidualMassless(m, pose, g, m.platform, tensions).norm(), 0.5);

  // Same thing with the catenary convention: H = t cos, force on B = -t sin (pulling up is positive).
  const double cos_elevation = std::sqrt(1 - sin_elevation * sin_elevation);
  EXPECT_LT(WrenchResidual(m, pose, g, m.platform, CableVector::Constant(4, t * cos_elevation),
                           CableVector::Constant(4, t * sin_elevation))
                .norm(),
            1e-10);
}

TEST(Wrench, MomentOfOffsetWeight) {
  RobotModel m;
  std::string error;
  ASSERT_EQ(LoadRobotModel(SharedDataPath("cogiro.json"), &m, &error), Status::kOk) << error;
  MassProperties body;
  body.mass_kg = 100;
  body.center_of_mass_m = Vector3(0.5, 0, 0);
  const Wrench w = GravityWrench(m, Pose{}, body);
  ASSERT_EQ(w.size(), 6);
  const double weight = 100 * m.gravity_m_per_s2;
  EXPECT_DOUBLE_EQ(w(2), -weight);
  EXPECT_DOUBLE_EQ(w(4), 0.5 * weight);  // r x F = (0.5,0,0) x (0,0,-W) = (0, 0.5 W, 0)
  EXPECT_DOUBLE_EQ(w(3), 0.0);
}

TEST(Wrench, LinearizedModelColumnsMatchTheForce) {
  RobotModel m;
  std::string error;
  ASSERT_EQ(LoadRobotModel(SharedDataPath("cogiro.json"), &m, &error), Status::kOk) << error;
  const Pose pose{Vector3(1, -2, 1.3), RotationFromXyzEuler(Vector3(0.05, -0.03, 0.2))};
  CableGeometries g;
  ASSERT_EQ(InverseKinematics(m, pose, &g), Status::kOk);
  const WrenchMatrix w = HorizontalForceWrenchMatrix(m, g);
  const Wrench f0 = LinearizedSagWrench(m, g);
  // With (20), vertical force on B = -(zb/xb H + w L / 2); WrenchResidual must agree with W H + f0 + gravity.
  CableVector h(8), fbz(8);
  for (int i = 0; i < 8; ++i) {
    h(i) = 1000 + 37 * i;
    fbz(i) = -(g[i].height_m / g[i].span_m * h(i) + 0.5 * m.cable.weight_per_length_n_per_m * g[i].chord_m);
  }
  const Wrench direct = WrenchResidual(m, pose, g, m.platform, h, fbz);
  const Wrench linear = w * h + f0 + GravityWrench(m, pose, m.platform);
  EXPECT_LT((direct - linear).norm(), 1e-9);
  EXPECT_GT(direct.norm(), 1.0);
}

}  // namespace
}  // namespace cdpr::robot
