// Which tension objective the setpoint planner takes: the polygon's centroid where it exists (m - n <= 2),
// the minimum-norm point of the same feasible set beyond (the centroid of a k-dimensional polytope is not
// computed). The distributions themselves are tested against their optimality conditions in
// tension/redundant_cables_test.cc; here the planner must hand back exactly the one of the two it should.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "coordinator/setpoint_planner.h"
#include "robot/pose.h"
#include "robot/robot_model.h"
#include "tension/linearized_distribution.h"
#include "tension/position_list.h"
#include "tension/problem.h"

namespace cdpr::coordinator {
namespace {

robot::RobotModel Load(const std::string& name) {
  robot::RobotModel robot;
  std::string error;
  EXPECT_EQ(robot::LoadRobotModel(robot::SharedDataPath(name + ".json"), &robot, &error), robot::Status::kOk) << error;
  return robot;
}

robot::Vector3 FirstTable1Position() {
  std::vector<robot::Vector3> list;
  std::string error;
  EXPECT_TRUE(
      tension::ReadPositionList(robot::SharedDataPath("cogiro.json"), "table1_static_poses_com_m", &list, &error))
      << error;
  return list.empty() ? robot::Vector3::Zero() : list.front();
}

void ExpectPlannerUses(const std::string& robot_name, tension::PolygonObjective objective) {
  const robot::RobotModel robot = Load(robot_name);
  robot::MassProperties body = robot.platform;
  body.mass_kg = 210.0;  // the papers' Table I payload with the platform
  const robot::Vector3 com = FirstTable1Position();
  const SetpointPlanner planner(robot, body, LengthModel::kOrder3);
  PosePlan plan;
  std::string error;
  ASSERT_TRUE(planner.Plan(com, robot::Matrix3::Identity(), &plan, &error)) << robot_name << ": " << error;
  ASSERT_EQ(plan.cable_count, robot.cable_count);

  const robot::Pose pose = robot::PoseFromCenterOfMass(com, robot::Matrix3::Identity(), body.center_of_mass_m);
  tension::TensionProblem problem;
  std::string message;
  ASSERT_EQ(tension::MakeProblem(robot, pose, body, &problem, &message), tension::Status::kOk) << message;
  tension::Distribution expected;
  ASSERT_EQ(tension::DistributeLinearized(problem, objective, &expected), tension::Status::kOk) << expected.message;
  for (int i = 0; i < robot.cable_count; ++i) {
    // The same computation on the same inputs: equal to the last bit.
    EXPECT_EQ(plan.cable[i].horizontal_force_n, expected.horizontal_force_n(i)) << robot_name << " cable " << i;
  }
}

TEST(SetpointPlannerRedundancy, EightCablesTakeThePolygonCentroid) {
  ExpectPlannerUses("cogiro", tension::PolygonObjective::kCentroid);
}

TEST(SetpointPlannerRedundancy, TwelveCablesTakeTheMinimumNormPoint) {
  ExpectPlannerUses("cogiro12", tension::PolygonObjective::kMinimumNorm);
}

}  // namespace
}  // namespace cdpr::coordinator
