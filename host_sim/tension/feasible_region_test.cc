// The polygon machinery on problems whose feasible sets are known by hand: the plane sum(t) = s cut by the
// cube [0, 1]^3 is a hexagon (s = 1.5) or a triangle (s = 2.5), both with centroid (s/3, s/3, s/3).
#include "feasible_region.h"

#include <gtest/gtest.h>

namespace cdpr::tension {
namespace {

NullSpaceForm SumForm(int m, double sum) {
  WrenchMatrix w = WrenchMatrix::Ones(1, m);
  Wrench rhs = Wrench::Constant(1, sum);
  NullSpaceForm form;
  EXPECT_EQ(DecomposeWrenchEquation(w, rhs, &form, nullptr), Status::kOk);
  return form;
}

TEST(FeasibleRegion, ParticularSolutionIsMinimumNormAndBasisOrthonormal) {
  const NullSpaceForm form = SumForm(3, 1.5);
  ASSERT_EQ(form.redundancy, 2);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(form.particular(i), 0.5, 1e-15);
  EXPECT_TRUE((form.basis.transpose() * form.basis).isIdentity(1e-14));
  EXPECT_LT((WrenchMatrix::Ones(1, 3) * form.basis).norm(), 1e-14);
}

TEST(FeasibleRegion, HexagonAndTriangleCentroids) {
  const CableVector lo = CableVector::Zero(3), hi = CableVector::Ones(3);
  for (const double sum : {1.5, 2.5}) {
    const NullSpaceForm form = SumForm(3, sum);
    FeasibleRegion region;
    ASSERT_EQ(BuildFeasibleRegion(form, lo, hi, 0.0, &region), Status::kOk);
    ASSERT_FALSE(region.empty);
    EXPECT_EQ(region.vertex_count, sum == 1.5 ? 6 : 3) << sum;
    const CableVector t = PointOf(form, RegionCentroid(region));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(t(i), sum / 3, 1e-12) << sum;
  }
}

TEST(FeasibleRegion, TrapezoidCentroidIsTheAreaCentroidNotTheVertexMean) {
  // sum = 1.5 with t1 <= 0.5: a trapezoid whose parallel sides (at t1 = 0 and t1 = 0.5) have lengths in the
  // ratio 1 : 2, so its centroid sits at t1 = h (a + 2b) / (3 (a + b)) = 5/18 (the vertex mean: 1/4).
  const NullSpaceForm form = SumForm(3, 1.5);
  CableVector hi = CableVector::Ones(3);
  hi(0) = 0.5;
  FeasibleRegion region;
  ASSERT_EQ(BuildFeasibleRegion(form, CableVector::Zero(3), hi, 0.0, &region), Status::kOk);
  ASSERT_EQ(region.vertex_count, 4);
  const CableVector t = PointOf(form, RegionCentroid(region));
  EXPECT_NEAR(t(0), 5.0 / 18, 1e-12);
  EXPECT_NEAR(t(1), 11.0 / 18, 1e-12);
  EXPECT_NEAR(t(2), 11.0 / 18, 1e-12);
}

TEST(FeasibleRegion, QuadraticMinimumOnTheBoundary) {
  // min ||t - (1, 1, 0)||^2 on sum = 1.5 in the cube: (0.75, 0.75, 0), on the face t3 = 0.
  const NullSpaceForm form = SumForm(3, 1.5);
  const CableVector lo = CableVector::Zero(3), hi = CableVector::Ones(3);
  FeasibleRegion region;
  ASSERT_EQ(BuildFeasibleRegion(form, lo, hi, 0.0, &region), Status::kOk);
  // ||p + N l - c||^2 = ||l||^2 + 2 l^T N^T (p - c) + const.
  CableVector target(3);
  target << 1, 1, -1;  // its projection on the plane, (7/6, 7/6, -5/6), is outside: t3 >= 0 binds
  const Eigen::Vector2d g = form.basis.transpose() * (form.particular - target);
  const CableVector t = PointOf(form, MinimizeQuadraticOnRegion(region, form, lo, hi, Eigen::Matrix2d::Identity(), g));
  EXPECT_NEAR(t(0), 0.75, 1e-12);
  EXPECT_NEAR(t(1), 0.75, 1e-12);
  EXPECT_NEAR(t(2), 0.0, 1e-12);
}

TEST(FeasibleRegion, EmptyPolygonNamesTheBoundsOfTheLeastViolatingPoint) {
  // sum = 3.3 in [0, 1]^3: the least-violating point is (1.1, 1.1, 1.1), every upper bound exceeded by 0.1.
  const NullSpaceForm form = SumForm(3, 3.3);
  const CableVector lo = CableVector::Zero(3), hi = CableVector::Ones(3);
  FeasibleRegion region;
  ASSERT_EQ(BuildFeasibleRegion(form, lo, hi, 0.0, &region), Status::kOk);
  EXPECT_TRUE(region.empty);
  Distribution d;
  FindLeastViolation(form, lo, hi, &d);
  ASSERT_EQ(d.violated_count, 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(d.violated[static_cast<std::size_t>(i)].upper);
    EXPECT_NEAR(d.violated[static_cast<std::size_t>(i)].excess_n, 0.1, 1e-8);
  }
}

TEST(FeasibleRegion, IntervalForOneRedundantCable) {
  // t1 + t2 = 1 with t in [0.2, 1]: t1 in [0.2, 0.8], midpoint 0.5.
  const NullSpaceForm form = SumForm(2, 1.0);
  FeasibleRegion region;
  ASSERT_EQ(BuildFeasibleRegion(form, CableVector::Constant(2, 0.2), CableVector::Ones(2), 0.0, &region), Status::kOk);
  ASSERT_FALSE(region.empty);
  const CableVector t = PointOf(form, RegionCentroid(region));
  EXPECT_NEAR(t(0), 0.5, 1e-14);
  EXPECT_NEAR(t(1), 0.5, 1e-14);
  EXPECT_NEAR(std::abs(region.interval_hi - region.interval_lo), 0.6 * std::sqrt(2.0), 1e-14);
}

TEST(FeasibleRegion, RankDeficientMatrixIsReported) {
  WrenchMatrix w(2, 3);
  w << 1, 2, 3, 2, 4, 6;
  NullSpaceForm form;
  std::string error;
  EXPECT_EQ(DecomposeWrenchEquation(w, Wrench::Ones(2), &form, &error), Status::kSingularWrenchMatrix);
  EXPECT_NE(error.find("rank"), std::string::npos) << error;
}

}  // namespace
}  // namespace cdpr::tension
