// The setpoint stream's payload schedule at its step edges, its planner per mass, and a pose it cannot plan.
#include "coordinator/setpoint_stream.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace cdpr::coordinator {
namespace {

TEST(MassSchedule, FixedMassAtEveryTime) {
  const MassSchedule fixed{500.0, {}, 1.0, 2.0};
  EXPECT_EQ(fixed.At(-1.0), 500.0);
  EXPECT_EQ(fixed.At(0.0), 500.0);
  EXPECT_EQ(fixed.At(1e6), 500.0);
}

TEST(MassSchedule, SweepStepsAtItsEdgesAndClampsOutside) {
  const MassSchedule sweep{500.0, {100.0, 200.0, 300.0}, 1.0, 2.0};
  EXPECT_EQ(sweep.At(0.0), 100.0);    // before the sweep starts: its first step
  EXPECT_EQ(sweep.At(1.0), 100.0);    // first step from start_s on
  EXPECT_EQ(sweep.At(2.999), 100.0);  // just before the second edge
  EXPECT_EQ(sweep.At(3.0), 200.0);    // the second step starts exactly at start_s + step_s
  EXPECT_EQ(sweep.At(5.0), 300.0);
  EXPECT_EQ(sweep.At(1e6), 300.0);  // after the sweep: its last step
}

class SetpointStreamTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    ASSERT_EQ(robot::LoadRobotModel(robot::SharedDataPath("cogiro.json"), &robot_, &error), robot::Status::kOk)
        << error;
  }
  robot::RobotModel robot_;
};

TEST_F(SetpointStreamTest, OnePlannerPerMassWithThatMass) {
  Trajectory trajectory;
  std::string error;
  ASSERT_TRUE(trajectory.Build({robot::Vector3(0, 0, 1.5)}, ProfileLimits{}, 0, 0.5, 1.0, &error)) << error;
  SetpointStream stream(robot_, trajectory, MassSchedule{500.0, {100.0, 200.0}, 0.0, 1.0}, SetpointStreamConfig{});
  const SetpointPlanner& first = stream.PlannerAt(0.0);
  EXPECT_EQ(first.body().mass_kg, 100.0);
  EXPECT_EQ(&stream.PlannerAt(0.5), &first);  // same mass: the cached planner
  const SetpointPlanner& second = stream.PlannerAt(1.0);
  EXPECT_NE(&second, &first);
  EXPECT_EQ(second.body().mass_kg, 200.0);
}

TEST_F(SetpointStreamTest, PoseOutsideTheWorkspaceIsRefusedWithTheReason) {
  Trajectory trajectory;
  std::string error;
  // 1 km above the frame: no tension distribution holds the platform there.
  ASSERT_TRUE(trajectory.Build({robot::Vector3(0, 0, 1000)}, ProfileLimits{}, 0, 0.5, 1.0, &error)) << error;
  SetpointStream stream(robot_, trajectory, MassSchedule{500.0, {}, 0.0, 1.0}, SetpointStreamConfig{});
  float length[kMaxWinches] = {};
  float tension[kMaxWinches] = {};
  EXPECT_FALSE(stream.Setpoints(0.0, robot_.cable_count, length, tension));
  EXPECT_FALSE(stream.plan_error().empty());
  EXPECT_EQ(stream.nu_max(), 0.0);  // nothing planned, nothing counted
}

}  // namespace
}  // namespace cdpr::coordinator
