#include "tension/catenary_distribution.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "cable/catenary.h"
#include "catenary_solve.h"
#include "tension/check.h"
#include "test_problems.h"

namespace cdpr::tension {
namespace {

constexpr double kResidualN = 1e-6;

// The methods run once from their straight-line start (papers/001 step 2), no continuation: the tests of the
// iterations' own behaviour.
IterationOptions Direct() {
  IterationOptions o;
  o.branch = BranchSearch::kDirect;
  return o;
}

TEST(CatenarySlopes, DerivativeMatchesCentralDifferenceOfTheFirmwareSlopes) {
  const robot::RobotModel robot = LoadRobot("camera_robot");
  const TensionProblem p = ProblemAt(robot, robot::Vector3(30, 20, 8), 50.0);
  for (const double h0 : {20.0, 200.0, 2000.0}) {
    const CableVector h = CableVector::Constant(p.cable_count, h0);
    CableVector s, ds;
    ASSERT_EQ(CatenarySlopesAndDerivatives(p, h, &s, &ds, nullptr), Status::kOk);
    for (int i = 0; i < p.cable_count; ++i) {
      const cable::PlaneEndpoint<double> end{p.cables[i].span_m, p.cables[i].height_m};
      cable::EndSlopes<double> up, down;
      const double step = 1e-4 * h0;
      ASSERT_EQ(cable::Slopes(h0 + step, end, p.weight_per_length_n_per_m, &up), cable::Status::kOk);
      ASSERT_EQ(cable::Slopes(h0 - step, end, p.weight_per_length_n_per_m, &down), cable::Status::kOk);
      const double central = (up.tan_beta_b - down.tan_beta_b) / (2 * step);
      EXPECT_NEAR(ds(i), central, 1e-6 * std::abs(central)) << "H = " << h0 << " cable " << i;
    }
  }
}

void ExpectBothConvergeAndAgree(const TensionProblem& p, const std::string& where) {
  Distribution b, c;
  ASSERT_EQ(DistributeLiuQiu(p, IterationOptions{}, &b), Status::kOk) << where << ": " << b.message;
  ASSERT_EQ(DistributeNewton(p, IterationOptions{}, &c), Status::kOk) << where << ": " << c.message;
  for (const Distribution* d : {&b, &c}) {
    const DistributionCheck k = CheckDistribution(p, CableModel::kCatenary, d->horizontal_force_n);
    EXPECT_TRUE(Passes(k, kResidualN)) << where << " |F| " << k.force_residual_n << " |M| " << k.moment_residual_n_m
                                       << " excess " << k.largest_bound_excess_n;
  }
  // The same fixed point: (b) stops within its tolerance of it, (c) converges quadratically onto it; both on
  // the branch continued from the straight-line solution, and so are the direct runs from the paper's start.
  EXPECT_LT((b.horizontal_force_n - c.horizontal_force_n).norm(), 1e-5) << where;
  EXPECT_LT(c.iterations, b.iterations) << where;
  EXPECT_EQ(b.branch, Branch::kContinuedFromStraightLine) << where;
  EXPECT_EQ(c.branch, Branch::kContinuedFromStraightLine) << where;
  Distribution b_direct, c_direct;
  ASSERT_EQ(DistributeLiuQiu(p, Direct(), &b_direct), Status::kOk) << where << ": " << b_direct.message;
  ASSERT_EQ(DistributeNewton(p, Direct(), &c_direct), Status::kOk) << where << ": " << c_direct.message;
  EXPECT_EQ(b_direct.branch, Branch::kContinuedFromStraightLine) << where;
  EXPECT_EQ(c_direct.branch, Branch::kContinuedFromStraightLine) << where;
  EXPECT_LT((b_direct.horizontal_force_n - c.horizontal_force_n).norm(), 1e-5) << where;
  EXPECT_LT(c_direct.iterations, b_direct.iterations) << where;
}

TEST(Catenary, CogiroTable1PosesBothMethodsConvergeToTheSameCheckedResult) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  for (const robot::Vector3& com : CogiroTable1Positions()) {
    ExpectBothConvergeAndAgree(
        ProblemAt(robot, com, 210.0),
        "CoGiRo Pc = " + std::to_string(com.x()) + "," + std::to_string(com.y()) + "," + std::to_string(com.z()));
  }
  // A tilted pose and the heavy payload of Fig. 3.
  robot::MassProperties body = robot.platform;
  body.mass_kg = 500;
  TensionProblem p;
  ASSERT_EQ(MakeProblem(robot, robot::PoseFromXyzEuler(robot::Vector3(1, -1, 1.5), robot::Vector3(0.05, -0.04, 0.1)),
                        body, &p, nullptr),
            Status::kOk);
  ExpectBothConvergeAndAgree(p, "CoGiRo tilted, 500 kg");
}

TEST(Catenary, CameraRobotLineBothMethodsConvergeToTheSameCheckedResult) {
  const robot::RobotModel robot = LoadRobot("camera_robot");
  for (const robot::Vector3& com : CameraLinePositions(6)) {
    ExpectBothConvergeAndAgree(ProblemAt(robot, com, robot.platform.mass_kg),
                               "camera Pc z = " + std::to_string(com.z()));
  }
}

TEST(Catenary, CameraRobotCentreIsSymmetric) {
  // At the centre of the rectangle the four cables are mirror images: equal H, and 4 v(H) = m g with the
  // firmware's slope (17).
  const robot::RobotModel robot = LoadRobot("camera_robot");
  const TensionProblem p = ProblemAt(robot, robot::Vector3(50, 45, 10), robot.platform.mass_kg);
  Distribution c;
  ASSERT_EQ(DistributeNewton(p, IterationOptions{}, &c), Status::kOk) << c.message;
  const double h = c.horizontal_force_n(0);
  EXPECT_LT(c.horizontal_force_n.maxCoeff() - c.horizontal_force_n.minCoeff(), 1e-9 * h);
  cable::EndSlopes<double> s;
  ASSERT_EQ(cable::Slopes(h, {p.cables[0].span_m, p.cables[0].height_m}, p.weight_per_length_n_per_m, &s),
            cable::Status::kOk);
  EXPECT_NEAR(4 * (-h * s.tan_beta_b), robot.platform.mass_kg * robot.gravity_m_per_s2, 1e-8);
}

TEST(Catenary, HeavierCablesSlowTheFixedPointThenStopItWhileNewtonConverges) {
  // The camera robot's cables made heavier: the fixed-point map of (b) contracts ever more weakly, then not
  // at all; (c) converges every time and its result passes the check.
  const robot::RobotModel robot = LoadRobot("camera_robot");
  const robot::Vector3 start(25, 25, 5);
  std::printf("camera robot at (25, 25, 5): weight x | (b) status, iterations | (c) status, iterations\n");
  int previous_b_iterations = 0;
  for (const double scale : {1.0, 1.3, 1.6, 1.7, 2.0}) {
    TensionProblem p = ProblemAt(robot, start, robot.platform.mass_kg);
    p.weight_per_length_n_per_m *= scale;
    Distribution b, c;
    // Each status is also b.status / c.status, printed and checked below.
    (void)DistributeLiuQiu(p, Direct(), &b);
    (void)DistributeNewton(p, Direct(), &c);
    std::printf("  %.1f | %-18s %3d | %-8s %2d\n", scale, Name(b.status), b.iterations, Name(c.status), c.iterations);
    ASSERT_EQ(c.status, Status::kOk) << scale << ": " << c.message;
    EXPECT_TRUE(Passes(CheckDistribution(p, CableModel::kCatenary, c.horizontal_force_n), kResidualN)) << scale;
    EXPECT_LT(c.iterations, 15) << scale;
    if (scale <= 1.6) {
      ASSERT_EQ(b.status, Status::kOk) << scale << ": " << b.message;
      EXPECT_GT(b.iterations, previous_b_iterations) << scale;
      previous_b_iterations = b.iterations;
    } else {
      // 1.7: the steps shrink too slowly to reach the tolerance within the 200 iterations; 2.0: the second
      // iterate's frozen-slope problem has no solution within the bounds.
      if (scale < 2.0) {
        EXPECT_EQ(b.status, Status::kNotConverged) << scale << ": " << b.message;
        EXPECT_EQ(b.iterations, IterationOptions{}.max_iterations);
        EXPECT_NE(b.message.find("limit reached"), std::string::npos) << b.message;
      } else {
        EXPECT_EQ(b.status, Status::kIterateInfeasible) << scale << ": " << b.message;
        EXPECT_NE(b.message.find("with the slopes of H^(j-1)"), std::string::npos) << b.message;
      }
    }
  }
}

TEST(Catenary, DoubledCableWeightFixedPointFailsNewtonConverges) {
  const robot::RobotModel robot = LoadRobot("camera_robot");
  for (const robot::Vector3& com : CameraLinePositions(6)) {
    TensionProblem p = ProblemAt(robot, com, robot.platform.mass_kg);
    p.weight_per_length_n_per_m *= 2;
    for (const InnerSolve inner : {InnerSolve::kMinimumVariance, InnerSolve::kMinimumNormThenOptimize}) {
      IterationOptions options = Direct();
      options.inner = inner;
      Distribution b;
      (void)DistributeLiuQiu(p, options, &b);  // the status is b.status, checked below
      // The iteration stops on the way: a frozen-slope problem without a bounded solution (min-variance) or a
      // negative horizontal force (literal minimum-norm iteration, whose J^+ f ignores the bounds).
      EXPECT_EQ(b.status, inner == InnerSolve::kMinimumVariance ? Status::kIterateInfeasible : Status::kSlopeUndefined)
          << com.transpose() << ": " << Name(b.status) << " " << b.message;
      EXPECT_LE(b.iterations, 3);
    }
    Distribution c;
    ASSERT_EQ(DistributeNewton(p, Direct(), &c), Status::kOk) << com.transpose() << ": " << c.message;
    EXPECT_TRUE(Passes(CheckDistribution(p, CableModel::kCatenary, c.horizontal_force_n), kResidualN));
  }
}

TEST(Catenary, LiteralStepSixLeavesAnEquilibriumResidualAwayFromSymmetry) {
  // papers/001 step 6 optimises once with the slopes of the minimum-norm fixed point; its H_o has other
  // slopes, so the catenary equilibrium is off by a little (the paper: H_o ~ H^(j) near symmetric poses).
  const robot::RobotModel robot = LoadRobot("cogiro");
  IterationOptions literal;
  literal.inner = InnerSolve::kMinimumNormThenOptimize;
  const TensionProblem p = ProblemAt(robot, robot::Vector3(5.0, 3.5, 0.5), 210.0);
  Distribution b;
  ASSERT_EQ(DistributeLiuQiu(p, literal, &b), Status::kOk) << b.message;
  const DistributionCheck k = CheckDistribution(p, CableModel::kCatenary, b.horizontal_force_n);
  EXPECT_GT(k.force_residual_n + k.moment_residual_n_m, 1e-3);
  EXPECT_EQ(k.violated_count, 0);
}

// Along the camera robot's line with twice the cable weight, the equilibrium continued from the straight-line
// solution moves continuously with the pose; Newton run once from the straight-line start lands on another
// equilibrium at a few samples (papers/001's figures computed that way mix branches). The oracle of "main" is
// continuity in the pose, which the continuation in the weight does not look at, and of "equilibrium" the
// check recomputed from H alone.
TEST(Catenary, DoubledWeightLineDefaultIsContinuousInThePoseDirectRunsLabelTheirJumps) {
  const robot::RobotModel robot = LoadRobot("camera_robot");
  const std::vector<robot::Vector3> line = CameraLinePositions(101);
  CableVector previous_main, previous_direct;
  int jumps_main = 0, jumps_direct = 0, secondary = 0, secondary_at_jumps = 0;
  bool previous_was_secondary = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    TensionProblem p = ProblemAt(robot, line[k], robot.platform.mass_kg);
    p.weight_per_length_n_per_m *= 2;
    Distribution main, direct;
    ASSERT_EQ(DistributeNewton(p, IterationOptions{}, &main), Status::kOk) << k << ": " << main.message;
    ASSERT_EQ(DistributeNewton(p, Direct(), &direct), Status::kOk) << k << ": " << direct.message;
    EXPECT_EQ(main.branch, Branch::kContinuedFromStraightLine) << k;
    ASSERT_NE(direct.branch, Branch::kUnchecked) << k;
    for (const Distribution* d : {&main, &direct}) {
      EXPECT_TRUE(Passes(CheckDistribution(p, CableModel::kCatenary, d->horizontal_force_n), kResidualN)) << k;
    }
    const bool is_secondary = direct.branch == Branch::kSecondary;
    secondary += is_secondary;
    if (is_secondary) {
      EXPECT_GT((direct.horizontal_force_n - main.horizontal_force_n).cwiseAbs().maxCoeff(), 100.0) << k;
    } else {
      EXPECT_LT((direct.horizontal_force_n - main.horizontal_force_n).cwiseAbs().maxCoeff(), 1e-3) << k;
    }
    if (k > 0) {
      // 0.4 m between samples: H moves by a few % on one branch, by tens of % when the branch changes.
      const auto jump = [](const CableVector& a, const CableVector& b) {
        return (a - b).cwiseAbs().maxCoeff() > 0.2 * b.cwiseAbs().maxCoeff();
      };
      jumps_main += jump(main.horizontal_force_n, previous_main);
      const bool direct_jump = jump(direct.horizontal_force_n, previous_direct);
      jumps_direct += direct_jump;
      secondary_at_jumps += direct_jump && (is_secondary || previous_was_secondary);
    }
    previous_main = main.horizontal_force_n;
    previous_direct = direct.horizontal_force_n;
    previous_was_secondary = is_secondary;
  }
  std::printf(
      "camera line, weight x2: direct Newton on a secondary equilibrium at %d of 101 samples, %d jumps "
      "(continued: %d)\n",
      secondary, jumps_direct, jumps_main);
  EXPECT_EQ(jumps_main, 0);
  EXPECT_GT(secondary, 0);
  EXPECT_EQ(secondary_at_jumps, jumps_direct);  // every jump of the direct runs is onto or off a labelled one
}

// papers/001's iteration as printed (steps 3-5 with the minimum-norm H = J^+ f, bounds ignored) at the start of
// the camera robot's line, stated weight: the steps first shrink, then grow again and an H_i turns negative,
// where the catenary has no slope. The project's variant (the bounded minimum-variance solution inside the loop)
// converges there to a checked equilibrium.
TEST(Catenary, LiteralIterationAtTheLineStartOscillatesAndGoesNegative) {
  const robot::RobotModel robot = LoadRobot("camera_robot");
  const TensionProblem p = ProblemAt(robot, robot::Vector3(25, 25, 5), robot.platform.mass_kg);
  IterationOptions literal = Direct();
  literal.inner = InnerSolve::kMinimumNormThenOptimize;
  IterationTrace trace;
  literal.trace = &trace;
  Distribution b;
  EXPECT_EQ(DistributeLiuQiu(p, literal, &b), Status::kSlopeUndefined) << b.message;
  ASSERT_GE(trace.count, 3);
  ASSERT_LE(trace.count, IterationTrace::kCapacity);
  int smallest_step = 0;
  for (int j = 1; j < trace.count; ++j) {
    if (trace.step_n[static_cast<std::size_t>(j)] < trace.step_n[static_cast<std::size_t>(smallest_step)]) {
      smallest_step = j;
    }
  }
  const std::size_t last = static_cast<std::size_t>(trace.count - 1);
  EXPECT_LT(smallest_step, trace.count - 1);  // not monotone: the steps grow again after their smallest
  EXPECT_GT(trace.step_n[last], 10 * trace.step_n[static_cast<std::size_t>(smallest_step)]);
  EXPECT_LT(trace.smallest_horizontal_force_n[last], 0.0);
  for (std::size_t j = 0; j < last; ++j) EXPECT_GT(trace.smallest_horizontal_force_n[j], 0.0) << j;
  Distribution project;
  ASSERT_EQ(DistributeLiuQiu(p, IterationOptions{}, &project), Status::kOk) << project.message;
  EXPECT_TRUE(Passes(CheckDistribution(p, CableModel::kCatenary, project.horizontal_force_n), kResidualN));
  EXPECT_EQ(project.branch, Branch::kContinuedFromStraightLine);
}

TEST(Catenary, TooLowTensionLimitIsInfeasible) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  TensionProblem p = ProblemAt(robot, robot::Vector3(0, 0, 1), 210.0);
  p.tension_max_n = 200;
  Distribution b, c;
  EXPECT_EQ(DistributeLiuQiu(p, IterationOptions{}, &b), Status::kInfeasible);
  EXPECT_NE(b.message.find("upper bound"), std::string::npos) << b.message;
  // (c) never solves a frozen-slope problem on the way, so it cannot certify the infeasibility: its Newton
  // iteration on the optimality conditions finds no decrease of their residual and says so.
  EXPECT_EQ(DistributeNewton(p, IterationOptions{}, &c), Status::kNotConverged) << c.message;
  EXPECT_NE(c.message.find("line search stalled"), std::string::npos) << c.message;
}

}  // namespace
}  // namespace cdpr::tension
