// Model error of the closed-form length (31) at each order against the exact elastic catenary, solved in long
// double (host_sim/catenary, Newton), at the CoGiRo poses of papers/000 Table I with 210 kg and the horizontal
// forces of the simplified static analysis (20). Printed for docs/cable_model_numerics.md; the assertions are
// the truncation orders: each order must improve on the last, and order 3 must be at the micrometre level.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cable/catenary.h"
#include "catenary/catenary.h"
#include "gtest/gtest.h"
#include "model_compare/model_comparison.h"
#include "robot/pose.h"
#include "tension/linearized_distribution.h"
#include "tension/position_list.h"
#include "tension/problem.h"

namespace cdpr::model_compare {
namespace {

TEST(SeriesModelError, EachOrderAgainstTheExactCatenaryAtTableIPoses) {
  robot::RobotModel robot;
  std::string error;
  const std::string path = robot::SharedDataPath("cogiro.json");
  ASSERT_EQ(robot::LoadRobotModel(path, &robot, &error), robot::Status::kOk) << error;
  std::vector<robot::Vector3> poses;
  ASSERT_TRUE(tension::ReadPositionList(path, "table1_static_poses_com_m", &poses, &error)) << error;
  const robot::MassProperties body = BodyWithMass(robot, 210);
  const cable::CableProperties<long double> exact_cable{robot.cable.weight_per_length_n_per_m,
                                                        robot.cable.axial_stiffness_n};
  const cable::CableProperties<double> cable{robot.cable.weight_per_length_n_per_m, robot.cable.axial_stiffness_n};
  double worst[4] = {0, 0, 0, 0};  // index 0: chord (massless)
  std::printf("pose  max|L0 - L0_exact| (um): massless, order 1, order 2, order 3\n");
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const robot::Pose pose = robot::PoseFromCenterOfMass(poses[k], robot::Matrix3::Identity(), body.center_of_mass_m);
    tension::TensionProblem p;
    ASSERT_EQ(tension::MakeProblem(robot, pose, body, &p, &error), tension::Status::kOk) << error;
    tension::Distribution d;
    ASSERT_EQ(tension::DistributeLinearized(p, tension::PolygonObjective::kCentroid, &d), tension::Status::kOk);
    double pose_worst[4] = {0, 0, 0, 0};
    for (int i = 0; i < robot.cable_count; ++i) {
      const auto& g = p.cables[i];
      catenary::CatenarySolution<long double> exact;
      ASSERT_EQ(catenary::SolveInverse<long double>({g.span_m, g.height_m}, d.horizontal_force_n(i), exact_cable,
                                                    nullptr, &exact),
                catenary::Status::kOk);
      const long double l_exact = exact.unstrained_length_m;
      pose_worst[0] = std::max(pose_worst[0], double(std::fabs(g.chord_m - l_exact)));
      for (int order = 1; order <= 3; ++order) {
        double l = 0;
        ASSERT_EQ(cable::UnstrainedLength(d.horizontal_force_n(i), cable::PlaneEndpoint<double>{g.span_m, g.height_m},
                                          cable, static_cast<cable::SeriesOrder>(order), &l),
                  cable::Status::kOk);
        pose_worst[order] = std::max(pose_worst[order], double(std::fabs(l - l_exact)));
      }
    }
    std::printf("P%-3zu %12.1f %10.1f %10.2f %10.4f\n", k + 1, 1e6 * pose_worst[0], 1e6 * pose_worst[1],
                1e6 * pose_worst[2], 1e6 * pose_worst[3]);
    for (int j = 0; j < 4; ++j) worst[j] = std::max(worst[j], pose_worst[j]);
  }
  std::printf("all   %12.1f %10.1f %10.2f %10.4f\n", 1e6 * worst[0], 1e6 * worst[1], 1e6 * worst[2], 1e6 * worst[3]);
  EXPECT_LT(worst[2], worst[1] / 10);
  EXPECT_LT(worst[3], worst[2] / 10);
  EXPECT_LT(worst[3], 5e-6);
}

}  // namespace
}  // namespace cdpr::model_compare
