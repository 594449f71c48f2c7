// Successful solves of (b) and (c) that end with cables at a tension bound, judged by an oracle that shares no
// code with them (optimality_oracle.h): the optimality conditions of the fixed point both compute.
// And the checker given catenary distributions that break a bound by hand-derived amounts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "optimality_oracle.h"
#include "robot/wrench.h"
#include "tension/catenary_distribution.h"
#include "tension/check.h"
#include "test_problems.h"

namespace cdpr::tension {
namespace {

using FixedPointConditions = OptimalityConditions;

FixedPointConditions Conditions(const TensionProblem& p, const CableVector& h, double active_n) {
  return CatenaryFixedPointConditions(p, h, active_n);
}

IterationOptions Options(BranchSearch branch) {
  IterationOptions o;
  o.branch = branch;
  return o;
}

void ExpectOptimalWithActiveBound(const TensionProblem& p, const Distribution& d, bool upper,
                                  const std::string& where) {
  ASSERT_EQ(d.status, Status::kOk) << where << ": " << d.message;
  const FixedPointConditions k = Conditions(p, d.horizontal_force_n, 1e-6);
  EXPECT_LT(k.equilibrium_n, 1e-6) << where;
  EXPECT_LT(k.stationarity_n, 1e-6) << where;
  EXPECT_LE(k.largest_excess_n, 1e-6) << where;
  EXPECT_GE(upper ? k.at_upper : k.at_lower, 1) << where;
  EXPECT_EQ(upper ? k.at_lower : k.at_upper, 0) << where;
  // Strictly positive multipliers: the bound holds the solution (without it the variance would be lower).
  EXPECT_GT(k.smallest_multiplier, 1e-3) << where;
}

// A bound moved to factor x (the extreme tension of the unconstrained solution) + shift_n: (b) and (c), run
// once from the straight line and continued in the weight, end on it at the same optimal point.
void ExpectBothEndOnTheBound(const robot::RobotModel& robot, int pose, double factor, double shift_n, bool upper) {
  TensionProblem p = ProblemAt(robot, CogiroTable1Positions()[static_cast<std::size_t>(pose)], 210.0);
  Distribution free;
  ASSERT_EQ(DistributeNewton(p, IterationOptions{}, &free), Status::kOk) << free.message;
  if (upper) {
    p.tension_max_n = factor * free.tension_b_n.maxCoeff() + shift_n;
  } else {
    p.tension_min_n = factor * free.tension_b_n.minCoeff() + shift_n;
  }
  for (const BranchSearch branch : {BranchSearch::kDirect, BranchSearch::kContinueFromStraightLine}) {
    const std::string where = "pose " + std::to_string(pose) + " x" + std::to_string(factor) + " + " +
                              std::to_string(shift_n) + (branch == BranchSearch::kDirect ? " direct" : " continued");
    Distribution b, c;
    // Each status is also b.status / c.status, which ExpectOptimalWithActiveBound checks.
    (void)DistributeLiuQiu(p, Options(branch), &b);
    (void)DistributeNewton(p, Options(branch), &c);
    ExpectOptimalWithActiveBound(p, b, upper, where + " (b)");
    ExpectOptimalWithActiveBound(p, c, upper, where + " (c)");
    EXPECT_LT((b.horizontal_force_n - c.horizontal_force_n).norm(), 1e-5) << where;
    // Newton with the analytic Jacobian of the active rows (dT/dH includes the slope's change): quadratic
    // convergence, a handful of steps from the straight line (4 to 6 here); a wrong derivative makes it linear.
    if (branch == BranchSearch::kDirect) {
      EXPECT_LE(c.iterations, 8) << where;
    }
  }
}

// The probe: tension_min raised to 1.05x the smallest tension of the unconstrained solution at
// CoGiRo's Table I poses. At poses 7 and 11 (b) ended at the raised bound with a checked kOk while (c) stopped
// with kNotConverged (||Phi(H) - H|| = 0.43 N and 30 N at the end): (c)'s active-set update dropped a bound in
// the same update that activated it (the free row's stationarity, ~0 of either sign, read as its multiplier),
// and converged on a point below the bound. (b) was right; both now end on the same optimal point.
TEST(ActiveBound, RaisedLowerBoundBothMethodsEndOnItAtTable1Poses) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  for (const int pose : {1, 2, 3, 7, 8, 9, 11}) ExpectBothEndOnTheBound(robot, pose, 1.05, 0.0, false);
}

// Pose 10 with the raised bound: the frozen-slope problem of (b)'s massless start (step 2) has no solution
// within the bounds, so (b) stops there; (c) starts from the lifted minimum-norm solution and converges.
TEST(ActiveBound, RaisedLowerBoundAtPose10OnlyNewtonConverges) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  TensionProblem p = ProblemAt(robot, CogiroTable1Positions()[10], 210.0);
  Distribution free;
  ASSERT_EQ(DistributeNewton(p, IterationOptions{}, &free), Status::kOk) << free.message;
  p.tension_min_n = 1.05 * free.tension_b_n.minCoeff();
  Distribution b, c;
  EXPECT_EQ(DistributeLiuQiu(p, Options(BranchSearch::kDirect), &b), Status::kInfeasible) << b.message;
  EXPECT_EQ(b.iterations, 0);
  (void)DistributeNewton(p, Options(BranchSearch::kDirect), &c);  // c.status, checked by the next line
  ExpectOptimalWithActiveBound(p, c, false, "pose 10 (c)");
}

// The bounds moved just past the unconstrained optimum by 0.5 N: a bound activated late (e.g. only once
// exceeded by 1 N) is then never activated, and the result breaks it.
TEST(ActiveBound, BoundsJustPastTheUnconstrainedOptimumBothMethodsEndOnThem) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  for (const int pose : {0, 3, 7, 11}) ExpectBothEndOnTheBound(robot, pose, 1.0, -0.5, true);
  // Not pose 0: there (b)'s massless start (step 2) already has no solution above the raised lower bound.
  for (const int pose : {3, 7, 9, 11}) ExpectBothEndOnTheBound(robot, pose, 1.0, 0.5, false);
}

// The upper bound lowered to 0.98x (at pose 0 that leaves no solution; 0.99x one that (b)'s iterates cannot
// reach from the straight line).
TEST(ActiveBound, LoweredUpperBoundBothMethodsEndOnIt) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  for (const int pose : {1, 4, 6, 10}) ExpectBothEndOnTheBound(robot, pose, 0.98, 0.0, true);
}

// The oracle itself: the unconstrained optimum breaks the raised bound by more than 1 N, and the constrained
// optimum read without its active bound has a stationarity residual (the bound's multiplier): the conditions
// are not met by chance.
TEST(ActiveBound, OracleRejectsAPointOffTheOptimum) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  TensionProblem p = ProblemAt(robot, CogiroTable1Positions()[7], 210.0);
  Distribution free;
  ASSERT_EQ(DistributeNewton(p, IterationOptions{}, &free), Status::kOk) << free.message;
  const FixedPointConditions at = Conditions(p, free.horizontal_force_n, 1e-6);
  EXPECT_LT(at.stationarity_n, 1e-6);
  EXPECT_EQ(at.at_lower + at.at_upper, 0);
  p.tension_min_n = 1.05 * free.tension_b_n.minCoeff();
  Distribution c;
  ASSERT_EQ(DistributeNewton(p, IterationOptions{}, &c), Status::kOk) << c.message;
  EXPECT_GT(Conditions(p, free.horizontal_force_n, 1e-6).largest_excess_n, 1.0);
  EXPECT_GT(Conditions(p, c.horizontal_force_n, -1.0).stationarity_n, 1e-3);  // -1: no bound taken as active
}

// A cable whose geometry is built from a chosen catenary, so that its tension at B is known by hand:
// z(x) = (H / w) (cosh(mu x + c) - cosh(c)) with c + mu xb = -ln 2 has tan(beta_b) = sinh(-ln 2) = -3/4 and
// T_B = H cosh(ln 2) = 5/4 H exactly; c + mu xb = 0 puts B at the lowest point, T_B = H.
void SetCableThroughCatenary(TensionProblem* p, int i, double h, bool tan_b_is_minus_three_quarters) {
  robot::CableGeometry& g = p->cables.cable[static_cast<std::size_t>(i)];
  const double w = p->weight_per_length_n_per_m;
  const double end_argument = tan_b_is_minus_three_quarters ? -std::log(2.0) : 0.0;
  const double c = end_argument - w * g.span_m / h;
  g.height_m = h / w * (std::cosh(end_argument) - std::cosh(c));
}

TEST(Check, CatenaryBoundsBrokenByHandDerivedAmounts) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  TensionProblem p = ProblemAt(robot, robot::Vector3(0, 0, 1), 210.0);
  const int m = p.cable_count;
  CableVector h = CableVector::Constant(m, 0.5 * (p.tension_min_n + p.tension_max_n));
  for (int i = 0; i < m; ++i) SetCableThroughCatenary(&p, i, h(i), false);  // T_B = H: inside
  EXPECT_EQ(CheckDistribution(p, CableModel::kCatenary, h).violated_count, 0);

  // Cable 2 at its lowest point with H = T_min - 0.5: below by 0.5 N.
  h(2) = p.tension_min_n - 0.5;
  SetCableThroughCatenary(&p, 2, h(2), false);
  DistributionCheck k = CheckDistribution(p, CableModel::kCatenary, h);
  EXPECT_EQ(k.violated_count, 1);
  EXPECT_NEAR(k.largest_bound_excess_n, 0.5, 1e-9);
  // Cable 5 with tan(beta_b) = -3/4: H = 4/5 (T_max + 0.25) is above by 0.25 N, although H itself is far
  // below T_max (a checker bounding H, or taking the chord slope, would pass it).
  h(5) = 0.8 * (p.tension_max_n + 0.25);
  SetCableThroughCatenary(&p, 5, h(5), true);
  k = CheckDistribution(p, CableModel::kCatenary, h);
  EXPECT_EQ(k.violated_count, 2);
  EXPECT_NEAR(k.largest_bound_excess_n, 0.5, 1e-9);
  h(2) = p.tension_min_n + 1.0;
  SetCableThroughCatenary(&p, 2, h(2), false);
  k = CheckDistribution(p, CableModel::kCatenary, h);
  EXPECT_EQ(k.violated_count, 1);
  EXPECT_NEAR(k.largest_bound_excess_n, 0.25, 1e-8);
  // Within the 1e-6 N tolerance and just beyond it.
  h(5) = 0.8 * (p.tension_max_n + 5e-7);
  SetCableThroughCatenary(&p, 5, h(5), true);
  EXPECT_EQ(CheckDistribution(p, CableModel::kCatenary, h).violated_count, 0);
  h(5) = 0.8 * (p.tension_max_n + 3e-6);
  SetCableThroughCatenary(&p, 5, h(5), true);
  EXPECT_EQ(CheckDistribution(p, CableModel::kCatenary, h).violated_count, 1);
}

// Bounds must be ordered strictly: equal bounds leave no room for any distribution to move in.
TEST(Problem, EqualBoundsAreRefusedNamingThem) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  TensionProblem p = ProblemAt(robot, robot::Vector3(0, 0, 1), 210.0);
  std::string error;
  p.tension_min_n = p.tension_max_n = 1000;
  EXPECT_EQ(ValidateProblem(p, &error), Status::kBadInput);
  EXPECT_NE(error.find("1000.000000, 1000.000000"), std::string::npos) << error;
  p.tension_min_n = std::nextafter(1000.0, 0.0);
  EXPECT_EQ(ValidateProblem(p, &error), Status::kOk) << error;
}

}  // namespace
}  // namespace cdpr::tension
