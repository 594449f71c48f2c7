#include "cable_dynamics/lumped_cable.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "cable_dynamics/block_tridiagonal.h"
#include "cable_dynamics/segment.h"
#include "cable_dynamics/static_solve.h"

namespace cdpr::cable_dynamics {
namespace {

CableParameters CoGiRoCable() {  // host_sim/data/cogiro.json
  CableParameters c;
  c.weight_per_length_n_per_m = 0.064 * 9.81;
  c.axial_stiffness_n = 287178.5;
  c.diameter_m = 0.004;
  c.drag_coefficient = 1.2;
  return c;
}

const Eigen::Vector3d kEndB(14.0, 0.0, -4.0);
constexpr double kLength = 14.4555;

LumpedCable MakeCable(const CableParameters& c, int segments = 20) {
  LumpedCable cable;
  EXPECT_EQ(LumpedCable::Create(c, Eigen::Vector3d::Zero(), kEndB, kLength, segments, &cable), "");
  return cable;
}

// End B pushed across the chord by a smooth 20 mm pulse of 0.05 s, then held.
EndState Pulse(double t) {
  EndState e;
  e.position_m = kEndB;
  if (t < 0.05) {
    const double s = std::sin(M_PI * t / 0.05);
    e.position_m.z() += 0.02 * s * s;
    e.velocity_m_per_s.z() = 0.02 * 2.0 * s * std::cos(M_PI * t / 0.05) * M_PI / 0.05;
  }
  return e;
}

TEST(BlockTridiagonal, MatchesADenseSolve) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Index n = 6;
  std::vector<Eigen::Matrix3d> diagonal(n), upper(n - 1);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Eigen::Matrix3d r = Eigen::Matrix3d::NullaryExpr([&]() { return u(rng); });
    diagonal[i] = r * r.transpose() +
                  10.0 * Eigen::Matrix3d::Identity();  // eigenvalues >= 10, off-diagonal blocks of norm <= 3: SPD
    dense.block<3, 3>(3 * i, 3 * i) = diagonal[i];
    if (i + 1 < n) {
      upper[i] = Eigen::Matrix3d::NullaryExpr([&]() { return u(rng); });
      dense.block<3, 3>(3 * i, 3 * i + 3) = upper[i];
      dense.block<3, 3>(3 * i + 3, 3 * i) = upper[i].transpose();
    }
  }
  std::vector<Eigen::Vector3d> x(n);
  Eigen::VectorXd b(3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    x[i] = Eigen::Vector3d::NullaryExpr([&]() { return u(rng); });
    b.segment<3>(3 * i) = x[i];
  }
  ASSERT_TRUE(SolveBlockTridiagonal(diagonal, upper, &x));
  const Eigen::VectorXd expected = dense.ldlt().solve(b);
  // A well-conditioned 18 x 18 system (condition number < 10): both solutions agree to ~1e-15.
  for (Eigen::Index i = 0; i < n; ++i) EXPECT_LT((x[i] - expected.segment<3>(3 * i)).norm(), 1e-12);
}

TEST(Segment, SlackCarriesNothingAndDampingNeverPushes) {
  CableParameters c = CoGiRoCable();
  c.internal_damping_n_s = 100.0;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const SegmentLoad slack = EvaluateSegment(c, 1.0, zero, {0.999, 0.0, 0.0}, zero, zero);
  EXPECT_EQ(slack.tension_n, 0.0);
  EXPECT_EQ(slack.stiffness_n_per_m, Eigen::Matrix3d::Zero());
  // Taut by 1e-5 (2.9 N elastic) but shortening at 1 m/s: the damping's -100 N would make it push.
  const SegmentLoad shortening = EvaluateSegment(c, 1.0, zero, {1.00001, 0.0, 0.0}, zero, {-1.0, 0.0, 0.0});
  EXPECT_EQ(shortening.tension_n, 0.0);
}

TEST(Segment, StiffnessIsTheDerivativeOfTheForce) {
  const CableParameters c = CoGiRoCable();
  const Eigen::Vector3d a(0.1, -0.2, 0.3), b(0.8, 0.1, -0.1), zero = Eigen::Vector3d::Zero();
  const double l0 = 0.99 * (b - a).norm();
  const SegmentLoad load = EvaluateSegment(c, l0, a, b, zero, zero);
  const double h = 1e-7;
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d bp = b, bm = b;
    bp(j) += h;
    bm(j) -= h;
    const SegmentLoad p = EvaluateSegment(c, l0, a, bp, zero, zero), m = EvaluateSegment(c, l0, a, bm, zero, zero);
    const Eigen::Vector3d numeric = (p.tension_n * p.unit - m.tension_n * m.unit) / (2.0 * h);
    // Central difference: truncation ~ h^2 * third derivative (EA/l0^2 ~ 4e5 N/m^3 * 1e-14), rounding
    // ~ eps * T / h (3e3 N * 2e-16 / 1e-7 = 6e-6 N/m): 1e-3 N/m of a 3e5 N/m stiffness covers both.
    EXPECT_LT((numeric - load.stiffness_n_per_m.col(j)).norm(), 1e-3) << "direction " << j;
  }
}

TEST(LumpedCable, StartsAtRestInItsOwnEquilibrium) {
  LumpedCable cable = MakeCable(CoGiRoCable());
  const std::vector<Eigen::Vector3d> start = cable.node_positions_m();
  EndState b;
  b.position_m = kEndB;
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(cable.Step(1e-3, b), "");
  // The static solve's residual (1e-13 of the chord) leaves a net node force of ~EA/l * 1e-12 m ~ 1e-6 N:
  // its motion over 1 s stays far below a micrometre.
  for (size_t i = 0; i < start.size(); ++i) EXPECT_LT((cable.node_positions_m()[i] - start[i]).norm(), 1e-6);
}

TEST(LumpedCable, SettlesBackToTheStaticShapeAfterADisturbance) {
  CableParameters c = CoGiRoCable();
  c.drag_coefficient = 2000.0;  // a viscous medium instead of air, so that the transverse modes die in seconds
  c.internal_damping_n_s = InternalDampingFromSegmentRatio(0.8, kLength / 20, c);
  LumpedCable cable = MakeCable(c);
  const Eigen::Vector3d static_force = cable.ForceOnEndB();
  double largest_change_n = 0.0;
  for (int k = 0; k < 10000; ++k) {
    ASSERT_EQ(cable.Step(1e-3, Pulse(cable.time_s() + 1e-3)), "");
    largest_change_n = std::max(largest_change_n, (cable.ForceOnEndB() - static_force).norm());
  }
  EXPECT_GT(largest_change_n, 10.0);  // the pulse did disturb it (a 20 mm move of a 2 kN, 14 m cable)
  // Settled: within 1e-5 of the 2 kN tension. The quadratic drag lets the last of the motion decay only as
  // 1/t (0.012 N left after 10 s), so this is the bound, not the static solve's 1e-13.
  EXPECT_LT((cable.ForceOnEndB() - static_force).norm(), 0.02);
}

TEST(LumpedCable, StaysBoundedWithAStepFiftyTimesTheExplicitLimit) {
  CableParameters c = CoGiRoCable();
  c.internal_damping_n_s = 0.0;  // nothing but the integrator may hold the axial modes down
  LumpedCable cable = MakeCable(c);
  const double static_tension = cable.ForceOnEndB().norm();
  double largest = 0.0, smallest = 1e300;
  // An explicit step would need dt < 2 / omega_axial = 0.35 ms here (lumped_cable.h).
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(cable.Step(0.0175, Pulse(cable.time_s() + 0.0175)), "");
    largest = std::max(largest, cable.ForceOnEndB().norm());
    smallest = std::min(smallest, cable.ForceOnEndB().norm());
  }
  // The pulse's quasi-static tension change is ~ EA/L0 * 20 mm * (across-chord share 0.27) ~ 100 N; an
  // unstable step would grow without bound. 500 N bounds the response with the transverse overshoot.
  EXPECT_LT(largest - static_tension, 500.0);
  EXPECT_LT(static_tension - smallest, 500.0);
}

TEST(LumpedCable, GoesSlackAndTautAgainWithoutPushing) {
  CableParameters c = CoGiRoCable();
  c.drag_coefficient = 2000.0;  // a viscous medium, so that the end state is at rest
  c.internal_damping_n_s = InternalDampingFromSegmentRatio(0.8, kLength / 20, c);
  LumpedCable cable = MakeCable(c);
  // End B moved 0.3 m toward A in 0.1 s: the chord (14.26 m) falls below the unstrained length, and the
  // cable drops into a slack hanging shape; then held for 25 s.
  const Eigen::Vector3d toward_a = -kEndB.normalized();
  double smallest_tension = 1e300;
  for (int k = 1; k <= 25000; ++k) {
    const double t = k * 1e-3, s = std::min(1.0, t / 0.1);
    EndState b;
    b.position_m = kEndB + 0.3 * s * toward_a;
    b.velocity_m_per_s = t < 0.1 ? Eigen::Vector3d(3.0 * toward_a) : Eigen::Vector3d::Zero();
    ASSERT_EQ(cable.Step(1e-3, b), "") << "t = " << t;
    for (int i = 0; i < cable.segment_count(); ++i)
      smallest_tension = std::min(smallest_tension, cable.segment_load(i).tension_n);
  }
  EXPECT_EQ(smallest_tension, 0.0);  // some segment went slack, and none pushed (a push would be < 0)
  StaticShape expected;
  ASSERT_EQ(
      SolveStatic(c, Eigen::Vector3d::Zero(), kEndB + 0.3 * toward_a, cable.segment_unstrained_lengths_m(), &expected),
      "");
  // Settled on the sagging static shape (a few newtons: the weight 9 N now hangs on a slack cable) within the
  // drag's slow 1/t tail (see SettlesBackToTheStaticShapeAfterADisturbance), 1e-3 of its tension.
  EXPECT_LT(expected.force_on_end_b_n.norm(), 100.0);
  EXPECT_LT((cable.ForceOnEndB() - expected.force_on_end_b_n).norm(), 1e-3 * expected.force_on_end_b_n.norm());
}

TEST(LumpedCable, PayingOutKeepsTheMeshAndTheLength) {
  LumpedCable cable = MakeCable(CoGiRoCable());
  ASSERT_EQ(cable.SetUnstrainedLength(kLength + 2.0), "");
  // 2 m more on 0.723 m segments: the first grows to 2.723 m and splits while above 1.5 nominal (1.084 m):
  // three times, down to 0.554 m.
  EXPECT_EQ(cable.segment_count(), 23);
  EXPECT_NEAR(cable.segment_unstrained_lengths_m().front(), kLength / 20 + 2.0 - 3 * kLength / 20, 1e-12);
  EXPECT_NEAR(cable.unstrained_length_m(), kLength + 2.0, 1e-12);
  ASSERT_EQ(cable.SetUnstrainedLength(kLength - 1.0), "");
  for (double l : cable.segment_unstrained_lengths_m()) {
    EXPECT_GT(l, 0.5 * kLength / 20);
    EXPECT_LT(l, 1.5 * kLength / 20);
  }
  EXPECT_NEAR(cable.unstrained_length_m(), kLength - 1.0, 1e-12);
  const int before = cable.segment_count();
  const std::string bad = cable.SetUnstrainedLength(-3.0);
  EXPECT_NE(bad.find("-3"), std::string::npos) << bad;
  EXPECT_EQ(cable.segment_count(), before);  // a refused length changes nothing
}

TEST(LumpedCable, ReelingInSlowlySettlesOnTheStaticTensionOfTheNewLength) {
  CableParameters c = CoGiRoCable();
  c.drag_coefficient = 2000.0;  // a viscous medium, so that the end state is at rest
  c.internal_damping_n_s = InternalDampingFromSegmentRatio(0.8, kLength / 20, c);
  LumpedCable cable = MakeCable(c);
  EndState b;
  b.position_m = kEndB;
  // 10 mm reeled in over 1 s (the tension rises by ~ EA * 0.01 / 14.5 = 200 N), then 9 s to settle.
  for (int k = 1; k <= 10000; ++k) {
    ASSERT_EQ(cable.SetUnstrainedLength(kLength - 0.01 * std::min(1.0, k * 1e-3)), "");
    ASSERT_EQ(cable.Step(1e-3, b), "");
  }
  StaticShape expected;
  ASSERT_EQ(SolveStatic(c, Eigen::Vector3d::Zero(), kEndB, cable.segment_unstrained_lengths_m(), &expected), "");
  EXPECT_GT(expected.force_on_end_b_n.norm() - 2000.0, 150.0);  // the reel-in did raise the tension
  // Settled on the static shape of the new length within 1e-5 of the tension (the drag's slow 1/t tail, see
  // SettlesBackToTheStaticShapeAfterADisturbance).
  EXPECT_LT((cable.ForceOnEndB() - expected.force_on_end_b_n).norm(), 0.02);
  EXPECT_LT((cable.ForceOnEndA() - expected.force_on_end_a_n).norm(), 0.02);
}

TEST(LumpedCable, BadInputNamesTheValue) {
  LumpedCable cable;
  std::string e = LumpedCable::Create(CoGiRoCable(), Eigen::Vector3d::Zero(), kEndB, kLength, 1, &cable);
  EXPECT_NE(e.find("segment count = 1"), std::string::npos) << e;
  e = LumpedCable::Create(CoGiRoCable(), Eigen::Vector3d::Zero(), kEndB, -2.5, 20, &cable);
  EXPECT_NE(e.find("-2.5"), std::string::npos) << e;
  CableParameters c = CoGiRoCable();
  c.axial_stiffness_n = std::nan("");
  e = LumpedCable::Create(c, Eigen::Vector3d::Zero(), kEndB, kLength, 20, &cable);
  EXPECT_NE(e.find("axial_stiffness_n = nan"), std::string::npos) << e;
  e = LumpedCable::Create(CoGiRoCable(), Eigen::Vector3d::Zero(), {0.0, 0.0, -5.0}, kLength, 20, &cable);
  EXPECT_NE(e.find("horizontal distance"), std::string::npos) << e;
  cable = MakeCable(CoGiRoCable());
  EndState b;
  b.position_m = kEndB;
  e = cable.Step(0.0, b);
  EXPECT_NE(e.find("time step = 0"), std::string::npos) << e;
}

}  // namespace
}  // namespace cdpr::cable_dynamics

namespace cdpr::cable_dynamics {
namespace {

// The drum feeds at 0.4 m/s (CoGiRo's winch speed in the main run) while end B moves along the chord so
// that the cable's stretch stays the same: the tension at A must stay the static one through every split
// (paying out) and merge (reeling in) of the segment at A. With the feed taken at the step's end, node 0 at
// rest and a split's node placed by the unstepped length, this tension is off by up to 169 N and steps by
// 125 N in one step at a split.
TEST(LumpedCable, FeedingAtASteadyRateKeepsTheTensionThroughSplitsAndMerges) {
  CableParameters c = CoGiRoCable();
  c.internal_damping_n_s = 183.0;  // the plant's Kelvin-Voigt coefficient for CoGiRo (docs/cable_dynamics.md)
  const Eigen::Vector3d along_chord = kEndB.normalized();
  for (const double feed_m_per_s : {0.4, -0.4}) {
    LumpedCable cable = MakeCable(c);
    const double tension_0 = cable.ForceOnEndA().norm();
    const double stretch = kEndB.norm() / kLength;  // B moves by the feed stretched as the cable is
    const int segments_0 = cable.segment_count();
    double previous = 0.0, largest_step = 0.0, largest_offset = 0.0;
    for (int k = 1; k <= 3000; ++k) {
      const double t = k * 1e-3;
      ASSERT_EQ(cable.SetUnstrainedLength(kLength + feed_m_per_s * t), "");
      EndState b;
      b.velocity_m_per_s = feed_m_per_s * stretch * along_chord;
      b.position_m = kEndB + t * b.velocity_m_per_s;
      ASSERT_EQ(cable.Step(1e-3, b), "");
      const double tension = cable.ForceOnEndA().norm();
      // After the start's transient (B and the drum start at full speed from rest): 0.1 s, 7 periods of the
      // axial ringing, which the theta step damps by 0.67 per step.
      if (t > 0.1) {
        largest_step = std::max(largest_step, std::fabs(tension - previous));
        largest_offset = std::max(largest_offset, std::fabs(tension - tension_0));
      }
      previous = tension;
    }
    // 1.2 m of feed on 0.72 m segments: two splits, or two merges.
    EXPECT_EQ(std::abs(cable.segment_count() - segments_0), 2) << feed_m_per_s;
    // B's motion keeps the stretch only to first order (the sag changes as the cable grows): 0.15 N measured
    // over the 1.2 m, bounded by 1 N; a step is bounded by the feedback frame's 0.1 N tension step (0.035 N
    // measured).
    EXPECT_LT(largest_offset, 1.0) << feed_m_per_s;
    EXPECT_LT(largest_step, 0.1) << feed_m_per_s;
  }
}

}  // namespace
}  // namespace cdpr::cable_dynamics
