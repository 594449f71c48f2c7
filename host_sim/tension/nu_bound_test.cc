// The nu_max lower bound of tension/nu_bound.h as a property of every tension distribution: the bound is
// recomputed here from the geometry and the mass alone (not from the problem's wrench, nor with the library's
// slopes), and every distribution the methods return is checked against it.
#include "tension/nu_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "tension/catenary_distribution.h"
#include "tension/check.h"
#include "tension/linearized_distribution.h"
#include "test_problems.h"

namespace cdpr::tension {
namespace {

// The inextensible catenary through A = (0, 0) and B = (xb, zb) with horizontal force h: a = h / w, the lowest
// point at x0 = xb / 2 - a asinh(zb / (2 a sinh(xb / (2 a)))) (from zb = 2 a sinh(xb / 2a) sinh((xb/2 - x0)/a)),
// the arc length s = sqrt(zb^2 + (2 a sinh(xb / (2 a)))^2). Long double, independent of cable::Slopes.
struct OracleCatenary {
  long double lowest_point_x_m;
  long double arc_length_m;
};

OracleCatenary Catenary(double xb, double zb, double h, double w) {
  const long double a = static_cast<long double>(h) / w;
  const long double k = 2 * a * std::sinh(static_cast<long double>(xb) / (2 * a));
  return {xb / 2.0L - a * std::asinh(zb / k), std::sqrt(static_cast<long double>(zb) * zb + k * k)};
}

bool SagsBelowAttachment(const OracleCatenary& c, double xb) {
  return c.lowest_point_x_m > 0 && c.lowest_point_x_m < xb;
}

// nu_max >= w sum |zb_i| / (m g + sum W_i / 2), W_i = w * length_i (nu_bound.h), recomputed.
long double OracleBound(const TensionProblem& p, double mass_kg, double gravity, const long double* lengths) {
  long double drop = 0, weight = 0;
  for (int i = 0; i < p.cable_count; ++i) {
    drop += -p.cables[i].height_m;
    weight += p.weight_per_length_n_per_m * lengths[i];
  }
  return p.weight_per_length_n_per_m * drop / (static_cast<long double>(mass_kg) * gravity + weight / 2);
}

long double OracleNuMax(const TensionProblem& p, const CableVector& h) {
  long double nu = 0;
  for (int i = 0; i < p.cable_count; ++i) {
    nu = std::max(nu, static_cast<long double>(p.weight_per_length_n_per_m) * p.cables[i].span_m / h(i));
  }
  return nu;
}

long double OracleChordBound(const TensionProblem& p, double mass_kg, double gravity) {
  long double chord[kMaxCables];
  for (int i = 0; i < p.cable_count; ++i) chord[i] = p.cables[i].chord_m;
  return OracleBound(p, mass_kg, gravity, chord);
}

// Also checks the distribution's report of sagging cables against the oracle's lowest points.
long double OracleArcBound(const TensionProblem& p, double mass_kg, double gravity, const Distribution& d,
                           int* sagging) {
  long double arc[kMaxCables];
  *sagging = 0;
  for (int i = 0; i < p.cable_count; ++i) {
    const OracleCatenary c =
        Catenary(p.cables[i].span_m, p.cables[i].height_m, d.horizontal_force_n(i), p.weight_per_length_n_per_m);
    arc[i] = c.arc_length_m;
    if (SagsBelowAttachment(c, p.cables[i].span_m)) {
      EXPECT_LT(*sagging, d.sagging_count);
      if (*sagging < d.sagging_count) {
        EXPECT_EQ(d.sagging_cables[static_cast<std::size_t>(*sagging)], i);
      }
      EXPECT_LT(d.vertical_force_b_n(i), 0) << "a cable sagging below B pulls B down";
      ++*sagging;
    }
  }
  EXPECT_EQ(*sagging, d.sagging_count);
  return OracleBound(p, mass_kg, gravity, arc);
}

constexpr long double kRounding = 1e-12L;  // relative: the bound and nu_max are sums and ratios of doubles

TEST(NuBound, LibraryBoundIsTheRecomputedOne) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  for (const double mass : {100.0, 210.0, 800.0}) {
    const TensionProblem p = ProblemAt(robot, robot::Vector3(-3, 2, 0.2), mass);
    const NuBound b = NuMaxLowerBoundOfChords(p);
    ASSERT_TRUE(b.applies);
    EXPECT_NEAR(b.nu_max_lower, OracleChordBound(p, mass, robot.gravity_m_per_s2), 1e-14) << mass;
  }
}

TEST(NuBound, DoesNotApplyWhenSomeAttachmentIsLevelWithOrAboveItsExit) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  TensionProblem p = ProblemAt(robot, robot::Vector3(0, 0, 1), 210);
  ASSERT_TRUE(NuMaxLowerBoundOfChords(p).applies);
  p.cables.cable[3].height_m = -1e-9;  // still below: applies
  EXPECT_TRUE(NuMaxLowerBoundOfChords(p).applies);
  p.cables.cable[3].height_m = 0;  // level: a cable that cannot lift at any tension
  EXPECT_FALSE(NuMaxLowerBoundOfChords(p).applies);
  p = ProblemAt(robot, robot::Vector3(0, 0, 1), 210);
  p.weight_per_length_n_per_m = 0;
  EXPECT_FALSE(NuMaxLowerBoundOfChords(p).applies);
}

TEST(NuBound, IsAttainedExactlyWhenEveryCableHasTheSameNu) {
  // Under (20), tbx_i = c xb_i gives every cable nu = w / c; the vertical balance fixes c, and that common nu
  // is the bound: the bound is tight, and 1e-9 less horizontal force lifts less than the weight.
  const robot::RobotModel robot = LoadRobot("cogiro");
  const double mass = 210;
  const TensionProblem p = ProblemAt(robot, robot::Vector3(2, 1, 1), mass);
  const double w = p.weight_per_length_n_per_m;
  double drop = 0, half_weight = 0;
  for (int i = 0; i < p.cable_count; ++i) {
    drop += -p.cables[i].height_m;
    half_weight += 0.5 * w * p.cables[i].chord_m;
  }
  const double c = (mass * robot.gravity_m_per_s2 + half_weight) / drop;
  CableVector h(p.cable_count);
  for (int i = 0; i < p.cable_count; ++i) h(i) = c * p.cables[i].span_m;
  EXPECT_NEAR(NuMax(p, h), NuMaxLowerBoundOfChords(p).nu_max_lower, 1e-15);
  double lift = 0;
  for (int i = 0; i < p.cable_count; ++i) {
    lift += (1 - 1e-9) * h(i) * -p.cables[i].height_m / p.cables[i].span_m - 0.5 * w * p.cables[i].chord_m;
  }
  EXPECT_LT(lift, mass * robot.gravity_m_per_s2);
  h(0) = 0;
  EXPECT_EQ(NuMax(p, h), std::numeric_limits<double>::infinity());
}

// Every distribution any method returns for CoGiRo's Table I poses at 100-800 kg satisfies the bound.
TEST(NuBound, HoldsForEveryDistributionOfCogiroTable1At100To800Kg) {
  const robot::RobotModel robot = LoadRobot("cogiro");
  const double g = robot.gravity_m_per_s2;
  int linearized = 0, catenary = 0;
  for (int step = 1; step <= 8; ++step) {
    const double mass = 100.0 * step;  // 100 .. 800 kg
    for (const robot::Vector3& com : CogiroTable1Positions()) {
      const TensionProblem p = ProblemAt(robot, com, mass);
      const std::string where = std::to_string(mass) + " kg at (" + std::to_string(com.x()) + ", " +
                                std::to_string(com.y()) + ", " + std::to_string(com.z()) + ")";
      const long double chord_bound = OracleChordBound(p, mass, g);
      for (const PolygonObjective objective : {PolygonObjective::kCentroid, PolygonObjective::kMinimumNorm}) {
        Distribution d;
        if (DistributeLinearized(p, objective, &d) != Status::kOk) {
          std::printf("  (a) %s: %s\n", where.c_str(), d.message.c_str());
          continue;
        }
        ++linearized;
        EXPECT_GE(OracleNuMax(p, d.horizontal_force_n), chord_bound * (1 - kRounding)) << where;
      }
      Distribution b, c;
      for (Distribution* d : {&b, &c}) {
        if ((d == &b ? DistributeLiuQiu(p, IterationOptions{}, d) : DistributeNewton(p, IterationOptions{}, d)) !=
            Status::kOk) {
          std::printf("  %s %s: %s\n", d == &b ? "(b)" : "(c)", where.c_str(), d->message.c_str());
          continue;
        }
        ++catenary;
        int sagging = 0;
        const long double arc_bound = OracleArcBound(p, mass, g, *d, &sagging);
        EXPECT_EQ(sagging, 0) << where;  // CoGiRo's cables are taut: the bound is a theorem here
        EXPECT_GE(OracleNuMax(p, d->horizontal_force_n), arc_bound * (1 - kRounding)) << where;
      }
    }
  }
  std::printf("CoGiRo Table I, 100-800 kg: %d linearized and %d catenary distributions checked\n", linearized,
              catenary);
  // 100 kg at P4 is too light for tau_min = 100 N under (20) (both objectives) and with straight cables, so
  // no branch continues from a straight-line solution there; everything else is returned.
  EXPECT_EQ(linearized, 2 * 12 * 8 - 2);
  EXPECT_EQ(catenary, 2 * 12 * 8 - 2);
}

// The camera robot's line at cable weights x1-x3 (papers/001 Section 4): the cables are long and some sag
// below their attachment near the start of the line, yet every returned distribution satisfies the bound.
TEST(NuBound, HoldsForEveryDistributionOfTheCameraRobotLineAtWeightX1ToX3) {
  const robot::RobotModel robot = LoadRobot("camera_robot");
  const double mass = robot.platform.mass_kg, g = robot.gravity_m_per_s2;
  int checked = 0, with_sagging = 0, searched = 0, secondaries = 0;
  for (const double scale : {1.0, 1.5, 2.0, 2.5, 3.0}) {
    const std::vector<robot::Vector3> line = CameraLinePositions(21);
    for (std::size_t sample = 0; sample < line.size(); ++sample) {
      const robot::Vector3& com = line[sample];
      TensionProblem p = ProblemAt(robot, com, mass);
      p.weight_per_length_n_per_m *= scale;
      Distribution b, c;
      for (Distribution* d : {&b, &c}) {
        if ((d == &b ? DistributeLiuQiu(p, IterationOptions{}, d) : DistributeNewton(p, IterationOptions{}, d)) !=
            Status::kOk) {
          continue;
        }
        ++checked;
        int sagging = 0;
        const long double bound = OracleArcBound(p, mass, g, *d, &sagging);
        with_sagging += sagging > 0;
        EXPECT_GE(OracleNuMax(p, d->horizontal_force_n), bound * (1 - kRounding)) << "x" << scale << " z " << com.z();
      }
      if (sample % 5 != 0) continue;
      // The other equilibria, asked for (every 5th sample): labelled, each a checked equilibrium with some cable
      // sagging below its attachment, and within the bound too.
      Distribution found[8];
      const int n = FindEquilibria(p, IterationOptions{}, 64, found, 8);
      ASSERT_GE(n, 1) << "x" << scale << " z " << com.z();
      EXPECT_EQ(found[0].branch, Branch::kContinuedFromStraightLine);
      EXPECT_LT((found[0].horizontal_force_n - c.horizontal_force_n).cwiseAbs().maxCoeff(), 1e-6);
      for (int k = 1; k < n; ++k) {
        const Distribution& e = found[k];
        EXPECT_EQ(e.branch, Branch::kSecondary);
        EXPECT_TRUE(Passes(CheckDistribution(p, CableModel::kCatenary, e.horizontal_force_n), 1e-6));
        for (int j = 0; j < k; ++j) {
          EXPECT_GT((e.horizontal_force_n - found[j].horizontal_force_n).cwiseAbs().maxCoeff(), 1.0);
        }
        int sagging = 0;
        const long double bound = OracleArcBound(p, mass, g, e, &sagging);
        EXPECT_GT(sagging, 0) << "x" << scale << " z " << com.z() << " secondary " << k;
        EXPECT_GE(OracleNuMax(p, e.horizontal_force_n), bound * (1 - kRounding))
            << "x" << scale << " z " << com.z() << " secondary " << k;
      }
      ++searched;
      secondaries += n - 1;
    }
  }
  std::printf("camera robot line: %d searches for other equilibria, %d found\n", searched, secondaries);
  // The fixed search finds two others at each of these samples and weights (camera_robot_line --equilibria).
  EXPECT_EQ(searched, 5 * 5);
  EXPECT_EQ(secondaries, 2 * searched);
  std::printf(
      "camera robot line, weight x1-x3: %d catenary distributions checked, %d with a cable sagging below "
      "its attachment\n",
      checked, with_sagging);
  EXPECT_GT(with_sagging, 0);  // the report was exercised
  // (c) at every sample; (b) at every sample of x1 and x1.5 (above, its iterates' frozen-slope problems become
  // infeasible, catenary_distribution_test.cc).
  EXPECT_EQ(checked, 5 * 21 + 2 * 21);
}

}  // namespace
}  // namespace cdpr::tension
