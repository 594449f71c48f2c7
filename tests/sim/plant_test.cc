// The plant against the coordinator's plan: with the order-3 lengths of a pose the exact-catenary platform
// settles within millimetres of that pose (papers/000 Fig. 3 reports dX of that order for R2), in equilibrium.
#include "sim/plant.h"

#include <cmath>

#include <gtest/gtest.h>

#include "coordinator/setpoint_planner.h"
#include "robot/wrench.h"

namespace cdpr::sim {
namespace {

robot::RobotModel LoadCogiro() {
  robot::RobotModel m;
  std::string error;
  EXPECT_EQ(robot::LoadRobotModel(robot::SharedDataPath("cogiro.json"), &m, &error), robot::Status::kOk) << error;
  return m;
}

robot::MassProperties Body(const robot::RobotModel& m, double mass_kg) {
  robot::MassProperties b = m.platform;
  b.mass_kg = mass_kg;
  return b;
}

TEST(Plant, SettlesNearThePlannedPoseAndBalancesGravity) {
  const robot::RobotModel m = LoadCogiro();
  const robot::MassProperties body = Body(m, 500);
  coordinator::SetpointPlanner planner(m, body, coordinator::LengthModel::kOrder3);
  coordinator::PosePlan plan;
  std::string error;
  ASSERT_TRUE(planner.Plan({0.5, -0.5, 1.0}, robot::Matrix3::Identity(), &plan, &error)) << error;
  double lengths[8];
  for (int i = 0; i < 8; ++i) lengths[i] = plan.cable[static_cast<std::size_t>(i)].unstrained_length_m;
  PlantConfig config;
  config.robot = m;
  config.body = body;
  Plant plant;
  ASSERT_TRUE(plant.Init(config, plan.pose, lengths, &error)) << error;
  const double dx = (plant.center_of_mass_m() - robot::Vector3(0.5, -0.5, 1.0)).norm();
  EXPECT_LT(dx, 0.01) << "order-3 lengths should place Pc within 1 cm";
  // Independent equilibrium check with the robot module's residual and the plant's cable forces.
  robot::CableGeometries g;
  ASSERT_EQ(robot::InverseKinematics(m, plant.pose(), &g), robot::Status::kOk);
  robot::CableVector h(8), v(8);
  for (int i = 0; i < 8; ++i) {
    h(i) = plant.cable(i).solution.horizontal_force_n;
    v(i) = plant.cable(i).solution.vertical_force_b_n;
    EXPECT_NEAR(plant.cable(i).geometry.span_m, g[i].span_m, 1e-12);
    // Exit-point tension from the catenary: |tau_a|^2 = H^2 + FAz^2, and the slope points down from A.
    EXPECT_LT(plant.cable(i).slope_a_rad, 0.0);
  }
  const robot::Wrench r = robot::WrenchResidual(m, plant.pose(), g, body, h, v);
  EXPECT_LT(r.norm(), 1e-5);
}

TEST(Plant, BrakedDrumsKeepThePlatformStill) {
  const robot::RobotModel m = LoadCogiro();
  const robot::MassProperties body = Body(m, 500);
  coordinator::SetpointPlanner planner(m, body, coordinator::LengthModel::kOrder3);
  coordinator::PosePlan plan;
  std::string error;
  ASSERT_TRUE(planner.Plan({0, 0, 1.0}, robot::Matrix3::Identity(), &plan, &error)) << error;
  double lengths[8];
  for (int i = 0; i < 8; ++i) lengths[i] = plan.cable[static_cast<std::size_t>(i)].unstrained_length_m;
  PlantConfig config;
  config.robot = m;
  config.body = body;
  Plant plant;
  ASSERT_TRUE(plant.Init(config, plan.pose, lengths, &error)) << error;
  const robot::Vector3 start = plant.center_of_mass_m();
  WinchIo io[8];
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(plant.Step(0.001, io, &error)) << error;
  EXPECT_LT((plant.center_of_mass_m() - start).norm(), 1e-9);
}

TEST(Plant, ReleasedDrumWithoutDrivePaysOutUnderTension) {
  const robot::RobotModel m = LoadCogiro();
  const robot::MassProperties body = Body(m, 500);
  coordinator::SetpointPlanner planner(m, body, coordinator::LengthModel::kOrder3);
  coordinator::PosePlan plan;
  std::string error;
  ASSERT_TRUE(planner.Plan({0, 0, 1.0}, robot::Matrix3::Identity(), &plan, &error)) << error;
  double lengths[8];
  for (int i = 0; i < 8; ++i) lengths[i] = plan.cable[static_cast<std::size_t>(i)].unstrained_length_m;
  PlantConfig config;
  config.robot = m;
  config.body = body;
  Plant plant;
  ASSERT_TRUE(plant.Init(config, plan.pose, lengths, &error)) << error;
  WinchIo io[8];
  io[0].out.brake_engaged = false;  // drive disabled, brake released: nothing holds drum 1
  const double t0 = plant.cable(0).solution.tension_a_n;
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(plant.Step(1e-4, io, &error)) << error;
  // After 10 ms the drum has accelerated at r T / J: L0 grows by about r * (r T / J) dt^2 / 2.
  const double expected = 0.0675 * (0.0675 * t0 / 0.27) * 0.01 * 0.01 / 2;
  EXPECT_NEAR(plant.drum(0).unstrained_length_m() - lengths[0], expected, 0.05 * expected);
}

}  // namespace
}  // namespace cdpr::sim
