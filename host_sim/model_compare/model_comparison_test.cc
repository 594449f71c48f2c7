#include "model_compare/model_comparison.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "robot/pose.h"
#include "robot/wrench.h"
#include "tension/linearized_distribution.h"
#include "tension/position_list.h"
#include "tension/problem.h"

namespace cdpr::model_compare {
namespace {

robot::RobotModel Cogiro() {
  robot::RobotModel robot;
  std::string error;
  EXPECT_EQ(robot::LoadRobotModel(robot::SharedDataPath("cogiro.json"), &robot, &error), robot::Status::kOk) << error;
  return robot;
}

TEST(MasslessDistribution, WeightZeroIsTheMasslessEquilibrium) {
  // (20) with w = 0 is the massless model: its tensions along the chords balance gravity exactly.
  const robot::RobotModel robot = Cogiro();
  const robot::MassProperties body = BodyWithMass(robot, 210);
  const robot::Pose pose =
      robot::PoseFromCenterOfMass(robot::Vector3(1.0, -0.5, 1.0), robot::Matrix3::Identity(), body.center_of_mass_m);
  tension::TensionProblem p;
  std::string error;
  ASSERT_EQ(tension::MakeProblem(robot, pose, body, &p, &error), tension::Status::kOk) << error;
  p.weight_per_length_n_per_m = 0;
  tension::Distribution d;
  ASSERT_EQ(tension::DistributeLinearized(p, tension::PolygonObjective::kCentroid, &d), tension::Status::kOk)
      << d.message;
  robot::CableVector t(robot.cable_count);
  for (int i = 0; i < robot.cable_count; ++i) t(i) = d.horizontal_force_n(i) * p.cables[i].chord_m / p.cables[i].span_m;
  const robot::Wrench r = robot::WrenchResidualMassless(robot, pose, p.cables, body, t);
  EXPECT_LT(r.norm(), 1e-8 * 210 * 9.81);
}

TEST(ModelComparison, HeftyModelsBeatTheMasslessOneAtTableIPoseP1) {
  // papers/000 Table I, P1 = (0, 0, 1), 210 kg: measured dX 11.9 cm (massless), 0.32 cm (R2). The simulated
  // plant must reproduce the ordering: the series with elasticity far closer than the massless model.
  const robot::RobotModel robot = Cogiro();
  const ComparisonInput input{&robot, BodyWithMass(robot, 210)};
  PoseComparison massless, r1, r2, r3;
  std::string error;
  const robot::Vector3 p1(0, 0, 1);
  ASSERT_TRUE(ComparePose(input, p1, CableModelKind::kMassless, nullptr, &massless, &error)) << error;
  ASSERT_TRUE(ComparePose(input, p1, CableModelKind::kSeriesOrder1, nullptr, &r1, &error)) << error;
  ASSERT_TRUE(ComparePose(input, p1, CableModelKind::kSeriesOrder2, nullptr, &r2, &error)) << error;
  ASSERT_TRUE(ComparePose(input, p1, CableModelKind::kSeriesOrder3, nullptr, &r3, &error)) << error;
  std::printf("P1 dX: massless %.4f m, r1 %.4f, r2 %.5f, r3 %.5f\n", massless.dx_m, r1.dx_m, r2.dx_m, r3.dx_m);
  EXPECT_GT(massless.dx_m, 0.05);
  EXPECT_LT(r2.dx_m, massless.dx_m / 10);
  EXPECT_LT(r3.dx_m, 0.005);
  // The platform sags below the target when the cables are too long.
  EXPECT_LT(massless.reached_com_m.z(), p1.z());
}

TEST(ModelComparison, CatenaryReferenceLengthsPutThePlatformOnTarget) {
  // The reference of dL (exact catenaries at the forces of the linearized distribution), fed to the plant,
  // lands the platform within the linearization error of (20): millimetres at most. Checks plant and reference.
  const robot::RobotModel robot = Cogiro();
  const ComparisonInput input{&robot, BodyWithMass(robot, 500)};
  PoseComparison r3;
  std::string error;
  ASSERT_TRUE(ComparePose(input, robot::Vector3(2, 1, 1.5), CableModelKind::kSeriesOrder3, nullptr, &r3, &error))
      << error;
  statics::Equilibrium eq;
  const robot::Pose target =
      robot::PoseFromCenterOfMass(robot::Vector3(2, 1, 1.5), robot::Matrix3::Identity(), input.body.center_of_mass_m);
  ASSERT_EQ(
      statics::SolveForwardStatics(robot, r3.catenary_unstrained_length_m, input.body, target, nullptr, &eq, &error),
      statics::Status::kOk)
      << error;
  const double dx = (eq.pose.position_m - target.position_m).norm();
  std::printf("catenary reference lengths: dX %.6f m (r3: %.6f m)\n", dx, r3.dx_m);
  EXPECT_LT(dx, 0.002);
  EXPECT_LE(r3.dl_m, 0.01);
}

// The vertical balance bounds nu_max from below for any equilibrium whose cables lift the platform
// (tension/nu_bound.h): nu_max >= w sum |zb_i| / (m g + sum_i w L0_i / 2). Checked here on the plant (exact
// elastic catenaries, forward statics) and on the distributions model_compare evaluates, over CoGiRo's Table I
// poses at 100-800 kg; the bound is recomputed from the plant's own geometry and lengths.
TEST(ModelComparison, PlantAndDistributionsRespectTheNuBoundOverTable1At100To800Kg) {
  const robot::RobotModel robot = Cogiro();
  std::vector<robot::Vector3> poses;
  std::string error;
  ASSERT_TRUE(
      tension::ReadPositionList(robot::SharedDataPath("cogiro.json"), "table1_static_poses_com_m", &poses, &error))
      << error;
  const double w = robot.cable.weight_per_length_n_per_m, g = robot.gravity_m_per_s2;
  int plants = 0;
  for (int step = 1; step <= 8; ++step) {
    const double mass = 100.0 * step;  // 100 .. 800 kg
    const ComparisonInput input{&robot, BodyWithMass(robot, mass)};
    for (const robot::Vector3& com : poses) {
      for (const CableModelKind model : {CableModelKind::kMassless, CableModelKind::kSeriesOrder2}) {
        PoseComparison r;
        if (!ComparePose(input, com, model, nullptr, &r, &error)) {
          EXPECT_EQ(mass, 100) << error;  // only the lightest load is infeasible anywhere (P4, tau_min)
          continue;
        }
        const robot::Pose target =
            robot::PoseFromCenterOfMass(com, robot::Matrix3::Identity(), input.body.center_of_mass_m);
        // The model's own distribution: the printed bound is the chord bound of the target pose.
        robot::CableGeometries at_target;
        ASSERT_EQ(robot::InverseKinematics(robot, target, &at_target), robot::Status::kOk);
        long double drop = 0, chords = 0;
        for (int i = 0; i < robot.cable_count; ++i) {
          drop += -at_target[i].height_m;
          chords += at_target[i].chord_m;
        }
        const long double chord_bound = w * drop / (mass * g + w * chords / 2);
        EXPECT_NEAR(r.nu_max_lower_bound, static_cast<double>(chord_bound), 1e-15);
        EXPECT_GE(r.nu_max, r.nu_max_lower_bound * (1 - 1e-12)) << Name(model) << " " << mass;
        // The plant at the model's lengths.
        statics::Equilibrium eq;
        ASSERT_EQ(statics::SolveForwardStatics(robot, r.unstrained_length_m, input.body, target, nullptr, &eq, &error),
                  statics::Status::kOk)
            << error;
        ++plants;
        long double plant_drop = 0, weight = 0, nu = 0;
        for (int i = 0; i < robot.cable_count; ++i) {
          EXPECT_GT(eq.vertical_force_b_n(i), 0) << "cable " << i << " pulls the platform down";
          plant_drop += -eq.geometry[i].height_m;
          weight += w * r.unstrained_length_m(i);
          nu = std::max(nu, static_cast<long double>(w) * eq.geometry[i].span_m / eq.horizontal_force_n(i));
        }
        EXPECT_GE(nu, w * plant_drop / (mass * g + weight / 2) * (1 - 1e-12L)) << Name(model) << " " << mass;
      }
    }
  }
  EXPECT_EQ(plants, 8 * 12 * 2 - 2);  // all but P4 at 100 kg, for both models
}

TEST(ModelComparison, InfeasiblePoseNamesTheBounds) {
  const robot::RobotModel robot = Cogiro();
  const ComparisonInput input{&robot, BodyWithMass(robot, 500)};
  PoseComparison r;
  std::string error;
  EXPECT_FALSE(ComparePose(input, robot::Vector3(7.0, 5.0, 5.0), CableModelKind::kSeriesOrder3, nullptr, &r, &error));
  EXPECT_NE(error.find("tension distribution"), std::string::npos) << error;
}

}  // namespace
}  // namespace cdpr::model_compare
