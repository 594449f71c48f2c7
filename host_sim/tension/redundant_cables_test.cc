// More than two redundant cables: the 12-cable CoGiRo variant of host_sim/data/cogiro12.json (m - n = 6) at
// CoGiRo's Table I poses with the papers' 210 kg. Every result is judged by optimality_oracle.h (the
// optimality conditions with multipliers found by least squares, and catenary slopes by bisection) and by
// CheckDistribution; the QP solver itself on problems whose answer is derived by hand, and against the
// polygon where both apply (m - n = 2).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bounded_qp.h"
#include "feasible_region.h"
#include "null_space.h"
#include "optimality_oracle.h"
#include "robot/wrench.h"
#include "tension/catenary_distribution.h"
#include "tension/check.h"
#include "tension/linearized_distribution.h"
#include "test_problems.h"

namespace cdpr::tension {
namespace {

// Equilibrium residuals and bound excesses: forces of ~1e3 N through 6 x 12 least squares leave ~1e-10 N;
// 1e-6 N is the tolerance CheckDistribution's Passes uses for bounds.
constexpr double kForceToleranceN = 1e-6;

// (a)'s optimality conditions for the minimum-norm objective, W tbx = f - f0 with W and f0 built here from the
// geometry: column i the wrench of (A_i - B_i) / xb_i, f0 the wrench of the half cable weights -w L_i / 2 e_z.
OptimalityConditions MinimumNormConditions(const robot::RobotModel& robot, const TensionProblem& p,
                                           const CableVector& tbx, double active_n) {
  TensionProblem shifted = p;
  for (int i = 0; i < p.cable_count; ++i) {
    const robot::CableGeometry& g = p.cables[i];
    const double half_weight_n = 0.5 * p.weight_per_length_n_per_m * (g.exit_point_m - g.attachment_world_m).norm();
    shifted.required_wrench_n -=
        robot::WrenchOfForce(robot::Vector3(0, 0, -half_weight_n), g.attachment_offset_m, p.dof);
  }
  const WrenchMatrix w = robot::HorizontalForceWrenchMatrix(robot, p.cables);
  return ConditionsAt(shifted, w, tbx, tbx, tbx, active_n);
}

void ExpectOptimal(const OptimalityConditions& k, const std::string& where) {
  EXPECT_LT(k.equilibrium_n, kForceToleranceN) << where;
  EXPECT_LT(k.stationarity_n, kForceToleranceN) << where;
  EXPECT_LE(k.largest_excess_n, kForceToleranceN) << where;
  // Every active bound holds the optimum: a multiplier > 0 (a negative one would mean releasing it lowers the
  // objective, i.e. not the optimum).
  if (k.at_lower + k.at_upper > 0) {
    EXPECT_GT(k.smallest_multiplier, 1e-3) << where;
  }
}

TEST(RedundantCables, TwelveCableRobotHasSixRedundantCables) {
  const robot::RobotModel robot = LoadRobot("cogiro12");
  EXPECT_EQ(robot.cable_count, 12);
  EXPECT_EQ(robot.dof(), 6);
}

TEST(RedundantCables, PolygonCentroidRefusesNamingTheRedundancy) {
  const robot::RobotModel robot = LoadRobot("cogiro12");
  const TensionProblem p = ProblemAt(robot, CogiroTable1Positions()[0], 210.0);
  Distribution d;
  EXPECT_EQ(DistributeLinearized(p, PolygonObjective::kCentroid, &d), Status::kUnsupportedRedundancy);
  EXPECT_NE(d.message.find("m - n = 6"), std::string::npos) << d.message;
}

TEST(RedundantCables, MinimumNormLinearizedIsOptimalAtTable1Poses) {
  const robot::RobotModel robot = LoadRobot("cogiro12");
  int pose = 0;
  for (const robot::Vector3& com : CogiroTable1Positions()) {
    const std::string where = "pose " + std::to_string(pose++);
    TensionProblem p = ProblemAt(robot, com, 210.0);
    // The robot file's 100 N lower bound on tbx leaves no linearized solution at pose 3 (the least-violating
    // point is 1.74 N short on seven cables); 10 N leaves one at every pose, and the raised bound below
    // makes a bound active at each.
    p.tension_min_n = 10;
    Distribution free;
    ASSERT_EQ(DistributeLinearized(p, PolygonObjective::kMinimumNorm, &free), Status::kOk) << where << free.message;
    EXPECT_TRUE(Passes(CheckDistribution(p, CableModel::kLinearized, free.horizontal_force_n), kForceToleranceN))
        << where;
    ExpectOptimal(MinimumNormConditions(robot, p, free.horizontal_force_n, 1e-6), where);
    // The lower bound raised 20 N past the smallest force of the free optimum: it must become active.
    p.tension_min_n = free.horizontal_force_n.minCoeff() + 20.0;
    Distribution raised;
    ASSERT_EQ(DistributeLinearized(p, PolygonObjective::kMinimumNorm, &raised), Status::kOk) << where << raised.message;
    const OptimalityConditions k = MinimumNormConditions(robot, p, raised.horizontal_force_n, 1e-6);
    ExpectOptimal(k, where + " raised");
    EXPECT_GE(k.at_lower, 1) << where;
    // The oracle is not met by chance: the free optimum breaks the raised bound, and the constrained optimum
    // read without its active bound leaves a stationarity residual (the bound's multiplier).
    EXPECT_GT(MinimumNormConditions(robot, p, free.horizontal_force_n, 1e-6).largest_excess_n, 1.0) << where;
    EXPECT_GT(MinimumNormConditions(robot, p, raised.horizontal_force_n, -1.0).stationarity_n, 1e-3) << where;
  }
}

TEST(RedundantCables, MinimumNormLinearizedReportsInfeasibleBounds) {
  const robot::RobotModel robot = LoadRobot("cogiro12");
  TensionProblem p = ProblemAt(robot, CogiroTable1Positions()[3], 210.0);
  // 12 cables cannot hold 210 kg and their own weight with every horizontal force below 20 N.
  p.tension_min_n = 10;
  p.tension_max_n = 20;
  Distribution d;
  ASSERT_EQ(DistributeLinearized(p, PolygonObjective::kMinimumNorm, &d), Status::kInfeasible);
  EXPECT_GE(d.violated_count, 1);
  EXPECT_NE(d.message.find("cable"), std::string::npos) << d.message;
  for (int i = 0; i < d.violated_count; ++i) EXPECT_GT(d.violated[static_cast<std::size_t>(i)].excess_n, 0) << i;
}

TEST(RedundantCables, NewtonAndLiuQiuMeetTheFixedPointConditionsAtTable1Poses) {
  const robot::RobotModel robot = LoadRobot("cogiro12");
  int pose = 0;
  for (const robot::Vector3& com : CogiroTable1Positions()) {
    const std::string where = "pose " + std::to_string(pose++);
    TensionProblem p = ProblemAt(robot, com, 210.0);
    Distribution c;
    ASSERT_EQ(DistributeNewton(p, IterationOptions{}, &c), Status::kOk) << where << ": " << c.message;
    EXPECT_TRUE(Passes(CheckDistribution(p, CableModel::kCatenary, c.horizontal_force_n), kForceToleranceN)) << where;
    ExpectOptimal(CatenaryFixedPointConditions(p, c.horizontal_force_n, 1e-6), where + " (c)");
    Distribution b;
    ASSERT_EQ(DistributeLiuQiu(p, IterationOptions{}, &b), Status::kOk) << where << ": " << b.message;
    // Both stop at ||Phi(H) - H|| <= 1e-7 N on the same fixed point; 1e-5 N leaves the contraction's factor.
    EXPECT_LT((b.horizontal_force_n - c.horizontal_force_n).norm(), 1e-5) << where;

    p.tension_min_n = 1.05 * c.tension_b_n.minCoeff();
    Distribution raised;
    ASSERT_EQ(DistributeNewton(p, IterationOptions{}, &raised), Status::kOk) << where << ": " << raised.message;
    const OptimalityConditions k = CatenaryFixedPointConditions(p, raised.horizontal_force_n, 1e-6);
    ExpectOptimal(k, where + " raised (c)");
    EXPECT_GE(k.at_lower, 1) << where;
  }
}

// The QP on a box: 1/2 ||l||^2 - c . l over 0 <= l_i <= 1 is minimised by clamp(c, 0, 1).
TEST(BoundedQp, BoxClampsTheUnconstrainedMinimum) {
  NullSpaceForm form;
  form.redundancy = 3;
  form.particular = CableVector::Zero(3);
  form.basis = NullBasis::Identity(3, 3);
  const NullVector c = (NullVector(3) << 2.0, -1.0, 0.5).finished();
  NullVector lambda;
  std::string error;
  ASSERT_EQ(MinimizeQuadraticOnBounds(form, CableVector::Zero(3), CableVector::Ones(3), NullMatrix::Identity(3, 3), -c,
                                      &lambda, &error),
            Status::kOk)
      << error;
  EXPECT_NEAR(lambda(0), 1.0, 1e-12);
  EXPECT_NEAR(lambda(1), 0.0, 1e-12);
  EXPECT_NEAR(lambda(2), 0.5, 1e-12);
}

// 0 <= l_i <= 1 and (l_1 + l_2 + l_3) / sqrt(3) >= 2 have no common point (the sum reaches only sqrt(3)).
// Widened by t the set is non-empty once sqrt(3) (1 + t) >= 2 - t: t* = (2 - sqrt(3)) / (1 + sqrt(3)), where
// it is the single point l = (1 + t*) (1, 1, 1), breaking all four bounds by t*.
TEST(BoundedQp, EmptySetIsReportedAndItsLeastViolationFound) {
  NullSpaceForm form;
  form.redundancy = 3;
  form.particular = CableVector::Zero(4);
  form.basis = NullBasis::Zero(4, 3);
  form.basis.topRows(3) = NullBasis::Identity(3, 3);
  form.basis.row(3).setConstant(1.0 / std::sqrt(3.0));
  const CableVector lower = (CableVector(4) << 0, 0, 0, 2).finished();
  const CableVector upper = (CableVector(4) << 1, 1, 1, 10).finished();
  NullVector lambda;
  std::string error;
  EXPECT_EQ(
      MinimizeQuadraticOnBounds(form, lower, upper, NullMatrix::Identity(3, 3), NullVector::Zero(3), &lambda, &error),
      Status::kInfeasible);
  EXPECT_FALSE(error.empty());
  Distribution d;
  FindLeastViolationOnBounds(form, lower, upper, &d);
  const double t_star = (2.0 - std::sqrt(3.0)) / (1.0 + std::sqrt(3.0));
  ASSERT_EQ(d.violated_count, 4);
  // The bisection stops at a width of 1e-9 relative; the slack of a bound test is 1e-9.
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(d.violated[static_cast<std::size_t>(i)].excess_n, t_star, 1e-8);
}

TEST(BoundedQp, NotPositiveDefiniteObjectiveIsRefused) {
  NullSpaceForm form;
  form.redundancy = 3;
  form.particular = CableVector::Zero(3);
  form.basis = NullBasis::Identity(3, 3);
  NullMatrix g = NullMatrix::Identity(3, 3);
  g(2, 2) = 0;
  NullVector lambda;
  std::string error;
  EXPECT_EQ(MinimizeQuadraticOnBounds(form, CableVector::Zero(3), CableVector::Ones(3), g, NullVector::Zero(3), &lambda,
                                      &error),
            Status::kBadInput);
  EXPECT_NE(error.find("positive definite"), std::string::npos) << error;
}

// Where the polygon exists (CoGiRo, m - n = 2) the QP and the polygon's edge search, two different methods,
// find the same minimum-norm point, also with the lower bound raised so that the optimum is on an edge.
TEST(BoundedQp, AgreesWithThePolygonOnCogiro) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  int compared = 0, compared_at_100_n = 0;
  for (const robot::Vector3& com : CogiroTable1Positions()) {
    const TensionProblem p = ProblemAt(robot, com, 210.0);
    const WrenchMatrix w = robot::HorizontalForceWrenchMatrix(robot, p.cables);
    NullSpaceForm form;
    std::string error;
    ASSERT_EQ(DecomposeWrenchEquation(w, p.required_wrench_n, &form, &error), Status::kOk) << error;
    for (const double lower_n : {100.0, 400.0, 700.0}) {
      const CableVector lower = CableVector::Constant(8, lower_n), upper = CableVector::Constant(8, 5000.0);
      FeasibleRegion region;
      ASSERT_EQ(BuildFeasibleRegion(form, lower, upper, 0.0, &region), Status::kOk);
      if (region.empty) continue;
      const Eigen::Vector2d polygon =
          MinimizeQuadraticOnRegion(region, form, lower, upper, Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
      NullVector qp;
      ASSERT_EQ(
          MinimizeQuadraticOnBounds(form, lower, upper, NullMatrix::Identity(2, 2), NullVector::Zero(2), &qp, &error),
          Status::kOk)
          << error;
      // Both exact up to rounding of forces of ~1e3 N.
      EXPECT_LT((qp - NullVector(polygon)).norm(), 1e-6) << com.transpose() << " lower " << lower_n;
      ++compared;
      compared_at_100_n += lower_n == 100.0;
    }
  }
  // Every Table I pose is feasible with the robot's 100 N (the centroid tests rely on it); some with more.
  EXPECT_EQ(compared_at_100_n, 12);
  EXPECT_GT(compared, 12);
}

}  // namespace
}  // namespace cdpr::tension
