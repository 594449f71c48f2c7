// The robots and poses the tension tests run on: CoGiRo at the 12 poses of table1_static_poses_com_m with the
// papers' 210 kg, and the camera robot along its line of papers/001 Section 4.1 with its 50 kg.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "robot/robot_model.h"
#include "tension/position_list.h"
#include "tension/problem.h"

namespace cdpr::tension {

inline robot::RobotModel LoadRobot(const std::string& name) {
  robot::RobotModel robot;
  std::string error;
  EXPECT_EQ(robot::LoadRobotModel(robot::SharedDataPath(name + ".json"), &robot, &error), robot::Status::kOk) << error;
  return robot;
}

inline std::vector<robot::Vector3> CogiroTable1Positions() {
  std::vector<robot::Vector3> list;
  std::string error;
  EXPECT_TRUE(ReadPositionList(robot::SharedDataPath("cogiro.json"), "table1_static_poses_com_m", &list, &error))
      << error;
  EXPECT_EQ(list.size(), 12u);
  return list;
}

inline std::vector<robot::Vector3> CameraLinePositions(int count) {
  std::vector<robot::Vector3> list;
  list.reserve(count > 0 ? static_cast<std::size_t>(count) : 0);
  const robot::Vector3 a(25, 25, 5), b(65, 53, 18);  // papers/001 Section 4.1
  for (int k = 0; k < count; ++k) list.push_back(a + (b - a) * k / (count - 1.0));
  return list;
}

inline TensionProblem ProblemAt(const robot::RobotModel& robot, const robot::Vector3& com, double mass_kg) {
  TensionProblem p;
  std::string error;
  EXPECT_EQ(ProblemAtCenterOfMass(robot, com, mass_kg, &p, &error), Status::kOk) << error;
  return p;
}

}  // namespace cdpr::tension
