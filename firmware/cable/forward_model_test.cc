// The explicit forward model against the elastic catenary (1a)/(1b) of papers/000 evaluated literally at
// s = 0 in __float128, from the same (float) measurements.
#include "cable/forward_model.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "cable/catenary.h"
#include "cable_reference/float128_math.h"
#include "gtest/gtest.h"

namespace cdpr::cable {
namespace {

using cable_reference::Quad;
using QM = ScalarMath<Quad>;

struct QuadEnd {
  Quad xb, zb, tbz, tau_b;
};

// (1a), (1b) at s = 0 with x(0) = z(0) = 0, solved for B; tension and slope at A given.
QuadEnd LiteralCableEnd(float tension_a, float tan_slope_a, float length, Quad w, Quad ea) {
  const Quad b = tan_slope_a, l0 = length;
  const Quad tbx = Quad(tension_a) / QM::Sqrt(1 + b * b);
  const Quad tbz = tbx * b + w * l0;
  const Quad tau_b = QM::Sqrt(tbx * tbx + tbz * tbz);
  const Quad tau_0 = QM::Sqrt(tbx * tbx + (tbz - w * l0) * (tbz - w * l0));  // (2) at s = 0
  QuadEnd e;
  e.xb = tbx * l0 / ea + tbx / w * QM::Log((tau_b + tbz) / (tau_0 + tbz - w * l0));
  e.zb = tbz * l0 / ea - w * l0 * l0 / (2 * ea) + (tau_b - tau_0) / w;
  e.tbz = tbz;
  e.tau_b = tau_b;
  return e;
}

TEST(ForwardModel, MatchesTheElasticCatenaryInQuadPrecision) {
  struct Cable {
    const char* name;
    float w, ea;
  } cables[] = {{"cogiro", 0.62784f, 35e9f * 8.2051e-6f}, {"camera_robot", 0.188f * 9.8f, 1e8f}};
  for (const Cable& c : cables) {
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> unit(0, 1);
    double worst_ratio = 0, worst_error = 0;
    for (int i = 0; i < 50000; ++i) {
      const float length = float(0.1 * std::pow(400.0, unit(rng)));                 // 0.1 .. 40 m
      const float tension = float(10.0 * std::pow(2000.0, unit(rng)));              // 10 .. 20000 N
      const float slope = float(std::tan((unit(rng) - 0.5) * 3.0));                 // -85 .. 85 deg
      if (c.w * length > 50.0f * tension / std::sqrt(1 + slope * slope)) continue;  // beyond kMaxNu
      CableEndEstimate<float> got;
      ASSERT_EQ(EstimateCableEnd(tension, slope, length, CableProperties<float>{c.w, c.ea}, &got), Status::kOk);
      const QuadEnd ref = LiteralCableEnd(tension, slope, length, c.w, c.ea);
      const double bound = 4e-6 + 2e-7 * length;
      const double ex = std::fabs(double(got.end.span_m) - double(ref.xb));
      const double ez = std::fabs(double(got.end.height_m) - double(ref.zb));
      worst_ratio = std::max(worst_ratio, std::max(ex, ez) / bound);
      worst_error = std::max(worst_error, std::max(ex, ez));
      EXPECT_NEAR(got.vertical_force_b_n, double(ref.tbz), 1e-6 * std::fabs(double(ref.tbz)) + 1e-5);
      EXPECT_NEAR(got.tension_b_n, double(ref.tau_b), 1e-6 * double(ref.tau_b));
    }
    std::printf("[%s] forward model: max |B error| %.3g m, max error/bound %.3f\n", c.name, worst_error, worst_ratio);
    EXPECT_LE(worst_ratio, 1.0);
  }
}

// In double the forward model has no float rounding to hide behind: every term of its short-cable series
// (asinh(d) / d for d < 1e-2) shows at 1e-12 of the cable's length.
TEST(ForwardModel, DoubleMatchesTheElasticCatenaryTo1e12) {
  const double w = 0.62784, ea = 35e9 * 8.2051e-6;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  int short_series = 0;
  for (int i = 0; i < 20000; ++i) {
    const float length = float(0.1 * std::pow(400.0, unit(rng)));
    const float tension = float(10.0 * std::pow(2000.0, unit(rng)));
    const float slope = float(std::tan((unit(rng) - 0.5) * 3.0));
    if (w * length > 50.0 * tension / std::sqrt(1.0 + double(slope) * slope)) continue;
    CableEndEstimate<double> got;
    ASSERT_EQ(EstimateCableEnd<double>(tension, slope, length, CableProperties<double>{w, ea}, &got), Status::kOk);
    const QuadEnd ref = LiteralCableEnd(tension, slope, length, w, ea);
    ASSERT_NEAR(got.end.span_m, double(ref.xb), 1e-12 * length) << length << " " << tension << " " << slope;
    ASSERT_NEAR(got.end.height_m, double(ref.zb), 1e-12 * length) << length << " " << tension << " " << slope;
    ASSERT_NEAR(got.tension_b_n, double(ref.tau_b), 1e-13 * double(ref.tau_b));
    const double lambda = w * length / got.horizontal_force_n;
    if (lambda < 5e-3) ++short_series;
  }
  EXPECT_GT(short_series, 1000);  // the series branch is exercised, not only the logarithm
}

TEST(ForwardModel, InvertsTheUnstrainedLengthSeries) {
  // B from the measurements, then (31) at order 3 from (tbx, B) gives L0 back to the closed form's own model
  // error: (31) integrates along the inextensible shape (9) instead of (8), an error of order eta^2 in L0 and
  // of order eta in the vertical force (eta = tension / EA0 = 0.009 here).
  const CableProperties<double> cable{0.62784, 35e9 * 8.2051e-6};
  CableEndEstimate<double> end;
  ASSERT_EQ(EstimateCableEnd(2500.0, 0.8, 9.0, cable, &end), Status::kOk);
  CableEvaluation<double> e;
  ASSERT_EQ(Evaluate(end.horizontal_force_n, end.end, cable, SeriesOrder::kThirdOrder, &e), Status::kOk);
  const double eta = 2500.0 / cable.axial_stiffness_n;
  EXPECT_NEAR(e.unstrained_length_m, 9.0, eta * eta * 9.0);
  EXPECT_NEAR(e.vertical_force_b_n, end.vertical_force_b_n, eta * std::fabs(end.vertical_force_b_n));
}

TEST(ForwardModel, BadMeasurementsHaveDistinctCodes) {
  const CableProperties<float> cable{0.62784f, 287178.5f};
  CableEndEstimate<float> out{};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(EstimateCableEnd(100.0f, 0.1f, 5.0f, cable, &out), Status::kOk);
  EXPECT_EQ(EstimateCableEnd(nan, 0.1f, 5.0f, cable, &out), Status::kNotFinite);
  EXPECT_EQ(EstimateCableEnd(100.0f, nan, 5.0f, cable, &out), Status::kNotFinite);
  EXPECT_EQ(EstimateCableEnd(100.0f, inf, 5.0f, cable, &out), Status::kSlopeNotBelowVertical);
  EXPECT_EQ(EstimateCableEnd(0.0f, 0.1f, 5.0f, cable, &out), Status::kTensionNotPositive);
  EXPECT_EQ(EstimateCableEnd(-3.0f, 0.1f, 5.0f, cable, &out), Status::kTensionNotPositive);
  EXPECT_EQ(EstimateCableEnd(100.0f, 0.1f, 0.0f, cable, &out), Status::kLengthNotPositive);
  EXPECT_EQ(EstimateCableEnd(100.0f, 0.1f, 5.0f, CableProperties<float>{0.0f, 1.0f}, &out), Status::kWeightNotPositive);
  EXPECT_EQ(EstimateCableEnd(0.01f, 0.1f, 5.0f, cable, &out), Status::kTooSlack);
  EXPECT_EQ(EstimateCableEnd(100.0f, 0.1f, 5.0f, cable, static_cast<CableEndEstimate<float>*>(nullptr)),
            Status::kNullOutput);
}

// The too-slack limit at its edge: with a level exit (tbx = T exactly) and w = 1, lambda = w L0 / tbx = 50 is the
// largest accepted (kMaxNu); one ulp more length is refused.
TEST(ForwardModel, SlackLimitAtItsEdge) {
  const CableProperties<float> cable{1.0f, 1e20f};
  CableEndEstimate<float> out{};
  EXPECT_EQ(EstimateCableEnd(1.0f, 0.0f, 50.0f, cable, &out), Status::kOk);
  EXPECT_EQ(EstimateCableEnd(1.0f, 0.0f, std::nextafter(50.0f, 100.0f), cable, &out), Status::kTooSlack);
  const CableProperties<double> heavy{1.0, 1e20};
  CableEndEstimate<double> d{};
  EXPECT_EQ(EstimateCableEnd(2.0, 0.0, 100.0, heavy, &d), Status::kOk);
  EXPECT_EQ(EstimateCableEnd(2.0, 0.0, std::nextafter(100.0, 200.0), heavy, &d), Status::kTooSlack);
}

}  // namespace
}  // namespace cdpr::cable
