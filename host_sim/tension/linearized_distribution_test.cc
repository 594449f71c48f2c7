#include "tension/linearized_distribution.h"

#include <gtest/gtest.h>

#include "tension/check.h"
#include "test_problems.h"

namespace cdpr::tension {
namespace {

constexpr double kResidualN = 1e-8;

TEST(Linearized, CogiroTable1PosesBothObjectivesPassTheCheck) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  for (const robot::Vector3& com : CogiroTable1Positions()) {
    const TensionProblem p = ProblemAt(robot, com, 210.0);
    for (const PolygonObjective objective : {PolygonObjective::kCentroid, PolygonObjective::kMinimumNorm}) {
      Distribution d;
      ASSERT_EQ(DistributeLinearized(p, objective, &d), Status::kOk) << d.message;
      const DistributionCheck c = CheckDistribution(p, CableModel::kLinearized, d.horizontal_force_n);
      EXPECT_TRUE(Passes(c, kResidualN)) << com.transpose() << " |F| " << c.force_residual_n << " |M| "
                                         << c.moment_residual_n_m << " excess " << c.largest_bound_excess_n;
      // The linearization error, seen through the catenary: small but not zero (nu ~ 1e-2 at these poses).
      const DistributionCheck exact = CheckDistribution(p, CableModel::kCatenary, d.horizontal_force_n);
      EXPECT_GT(exact.force_residual_n, 1e-4);
      EXPECT_LT(exact.force_residual_n, 1.0);
    }
  }
}

TEST(Linearized, CentroidIsInteriorAndMinimumNormIsSmaller) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  for (const robot::Vector3& com : CogiroTable1Positions()) {
    const TensionProblem p = ProblemAt(robot, com, 210.0);
    Distribution centroid, least;
    ASSERT_EQ(DistributeLinearized(p, PolygonObjective::kCentroid, &centroid), Status::kOk);
    ASSERT_EQ(DistributeLinearized(p, PolygonObjective::kMinimumNorm, &least), Status::kOk);
    EXPECT_LT(CheckDistribution(p, CableModel::kLinearized, centroid.horizontal_force_n).largest_bound_excess_n, 0);
    EXPECT_LE(least.horizontal_force_n.norm(), centroid.horizontal_force_n.norm() + 1e-9);
  }
}

TEST(Linearized, SolutionMovesContinuouslyAlongATrajectory) {
  // 2 m in 5 mm steps from the centre towards a corner, 500 kg (papers/000 Fig. 3's mass): the horizontal
  // forces change by ~100 N per metre, so a 5 mm step moving any of them by more than 5 N is a jump.
  const robot::RobotModel robot = LoadRobot("cogiro");
  for (const PolygonObjective objective : {PolygonObjective::kCentroid, PolygonObjective::kMinimumNorm}) {
    CableVector previous;
    double largest_change = 0;
    for (int k = 0; k <= 400; ++k) {
      const robot::Vector3 com = robot::Vector3(0, 0, 1) + robot::Vector3(4, 3, 0.5) * (k / 1000.0);
      const TensionProblem p = ProblemAt(robot, com, 500.0);
      Distribution d;
      ASSERT_EQ(DistributeLinearized(p, objective, &d), Status::kOk) << com.transpose() << ": " << d.message;
      if (k > 0) largest_change = std::max(largest_change, (d.horizontal_force_n - previous).cwiseAbs().maxCoeff());
      previous = d.horizontal_force_n;
    }
    EXPECT_LT(largest_change, 5.0) << (objective == PolygonObjective::kCentroid ? "centroid" : "min-norm");
    EXPECT_GT(largest_change, 0.01);  // it does move
  }
}

TEST(Linearized, TooLowUpperBoundIsInfeasibleAndNamesTheUpperBounds) {
  // 210 kg on 8 cables cannot be carried with every tbx <= 150 N (the weight alone asks for more).
  const robot::RobotModel robot = LoadRobot("cogiro");
  TensionProblem p = ProblemAt(robot, robot::Vector3(0, 0, 1), 210.0);
  p.tension_max_n = 150.0;
  Distribution d;
  ASSERT_EQ(DistributeLinearized(p, PolygonObjective::kCentroid, &d), Status::kInfeasible);
  ASSERT_GT(d.violated_count, 0);
  for (int i = 0; i < d.violated_count; ++i) EXPECT_TRUE(d.violated[static_cast<std::size_t>(i)].upper);
  EXPECT_NE(d.message.find("upper bound"), std::string::npos) << d.message;
  // The least-violating point still balances the wrench: only the bounds fail.
  const DistributionCheck c = CheckDistribution(p, CableModel::kLinearized, d.horizontal_force_n);
  EXPECT_LT(c.force_residual_n, kResidualN);
  EXPECT_GT(c.violated_count, 0);
}

TEST(Linearized, CameraRobotIntervalPassesTheCheck) {
  const robot::RobotModel robot = LoadRobot("camera_robot");
  for (const robot::Vector3& com : CameraLinePositions(11)) {
    const TensionProblem p = ProblemAt(robot, com, robot.platform.mass_kg);
    Distribution d;
    ASSERT_EQ(DistributeLinearized(p, PolygonObjective::kCentroid, &d), Status::kOk) << d.message;
    EXPECT_TRUE(Passes(CheckDistribution(p, CableModel::kLinearized, d.horizontal_force_n), kResidualN));
  }
}

TEST(Linearized, BadInputNamesTheValue) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  TensionProblem p = ProblemAt(robot, robot::Vector3(0, 0, 1), 210.0);
  p.tension_min_n = 6000;
  Distribution d;
  EXPECT_EQ(DistributeLinearized(p, PolygonObjective::kCentroid, &d), Status::kBadInput);
  EXPECT_NE(d.message.find("6000"), std::string::npos) << d.message;
}

TEST(Linearized, CoincidentCablesAreSingular) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  TensionProblem p = ProblemAt(robot, robot::Vector3(0, 0, 1), 210.0);
  for (int i = 1; i < p.cable_count; ++i) p.cables.cable[static_cast<std::size_t>(i)] = p.cables[0];
  Distribution d;
  EXPECT_EQ(DistributeLinearized(p, PolygonObjective::kCentroid, &d), Status::kSingularWrenchMatrix);
}

// The checker itself, given distributions that break a bound by a known amount (it must not only ever see
// the solvers' good ones): in the linearized model the bounds are on tbx (24), with a tolerance of 1e-6 N.
TEST(Check, CountsEveryBoundExceededBeyondItsTolerance) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  const TensionProblem p = ProblemAt(robot, robot::Vector3(0, 0, 1), 210.0);
  const int m = robot.cable_count;
  const CableVector inside = CableVector::Constant(m, 0.5 * (p.tension_min_n + p.tension_max_n));
  EXPECT_EQ(CheckDistribution(p, CableModel::kLinearized, inside).violated_count, 0);

  CableVector h = inside;
  h(0) = p.tension_min_n - 0.5;
  DistributionCheck c = CheckDistribution(p, CableModel::kLinearized, h);
  EXPECT_EQ(c.violated_count, 1);
  EXPECT_NEAR(c.largest_bound_excess_n, 0.5, 1e-9);
  h(0) = p.tension_min_n - 5e-7;  // within the tolerance
  EXPECT_EQ(CheckDistribution(p, CableModel::kLinearized, h).violated_count, 0);
  h(0) = p.tension_min_n - 2e-6;  // just beyond it
  EXPECT_EQ(CheckDistribution(p, CableModel::kLinearized, h).violated_count, 1);

  h = inside;
  h(3) = p.tension_max_n + 0.5;
  h(5) = p.tension_min_n - 0.25;
  c = CheckDistribution(p, CableModel::kLinearized, h);
  EXPECT_EQ(c.violated_count, 2);
  EXPECT_NEAR(c.largest_bound_excess_n, 0.5, 1e-9);
}

// Passes asks for every part of the check: force, moment and bounds, each at its own edge.
TEST(Check, PassesNeedsForceMomentAndBounds) {
  DistributionCheck c;
  EXPECT_TRUE(Passes(c, 1e-6));
  c.force_residual_n = 1e-6;
  EXPECT_TRUE(Passes(c, 1e-6));  // at the tolerance
  c.force_residual_n = 2e-6;
  EXPECT_FALSE(Passes(c, 1e-6));
  c = DistributionCheck{};
  c.moment_residual_n_m = 2e-6;
  EXPECT_FALSE(Passes(c, 1e-6));
  c = DistributionCheck{};
  c.violated_count = 1;
  EXPECT_FALSE(Passes(c, 1e-6));
}

}  // namespace
}  // namespace cdpr::tension
