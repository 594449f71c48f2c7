// Edge cases and closed-form checks of the cable model. Expected values come from independent formulas
// (the symmetric catenary, the straight cable, the series' own definition), never from the code under test.
#include "cable/catenary.h"

#include <cmath>
#include <limits>

#include "gtest/gtest.h"

namespace cdpr::cable {
namespace {

constexpr CableProperties<float> kCogiro{0.62784f, 35e9f * 8.2051e-6f};
constexpr CableProperties<double> kCogiroD{0.62784, 35e9 * 8.2051e-6};

CableEvaluation<double> MustEvaluate(double tbx, double xb, double zb, SeriesOrder order,
                                     CableProperties<double> cable = kCogiroD) {
  CableEvaluation<double> e{};
  EXPECT_EQ(Evaluate(tbx, PlaneEndpoint<double>{xb, zb}, cable, order, &e), Status::kOk);
  return e;
}

TEST(CableModel, LevelSpanMatchesTheSymmetricCatenary) {
  // zb = 0: z = (1/mu)(cosh(mu x - h) - cosh h), length (2/mu) sinh(h), tan(beta_b) = sinh(h) = -tan(beta_a).
  const double tbx = 150.0, xb = 12.0, w = kCogiroD.weight_per_length_n_per_m;
  const double mu = w / tbx, h = mu * xb / 2;
  const auto e = MustEvaluate(tbx, xb, 0.0, SeriesOrder::kMassOnly);
  EXPECT_NEAR(e.unstrained_length_m, 2.0 / mu * std::sinh(h), 1e-12);
  EXPECT_NEAR(e.tan_beta_b, std::sinh(h), 1e-15);
  EXPECT_NEAR(e.tan_beta_a, -std::sinh(h), 1e-15);
  EXPECT_NEAR(e.nu, w * xb / tbx, 1e-16);
}

TEST(CableModel, TautCableTendsToTheStretchedChord) {
  // With w -> 0 the cable is straight: L0 -> chord (1 - T/EA + (T/EA)^2), T = tbx * chord / xb.
  const CableProperties<double> light{1e-9, 1e5};
  const double tbx = 2000.0, xb = 3.0, zb = 4.0, chord = 5.0, strain = tbx * chord / xb / 1e5;
  const auto e = MustEvaluate(tbx, xb, zb, SeriesOrder::kThirdOrder, light);
  EXPECT_NEAR(e.unstrained_length_m, chord * (1 - strain + strain * strain), 1e-9);
  EXPECT_NEAR(e.tan_beta_b, zb / xb, 1e-9);
  EXPECT_NEAR(e.tan_beta_a, zb / xb, 1e-9);
  EXPECT_NEAR(e.tension_b_n, tbx * chord / xb, 1e-6);
}

TEST(CableModel, SeriesTermsMatchTheirIntegrals) {
  // Order k adds (-1)^(k+1) (tbx/EA)^(k-1) * integral of cosh^k(mu x + C1) dx over [0, xb]; integrate by
  // Simpson in double with C1 from a 1-D bisection on (13), independent of the closed forms.
  const double tbx = 40.0, xb = 20.0, zb = -6.0, w = 1.8424, ea = 1e5;
  const double mu = w / tbx;
  auto height_error = [&](double c1) { return (std::cosh(mu * xb + c1) - std::cosh(c1)) / mu - zb; };
  double lo = -20, hi = 20;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (height_error(mid) > 0 ? hi : lo) = mid;
  }
  const double c1 = 0.5 * (lo + hi);
  auto integral = [&](int power) {
    const int n = 20000;
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
      const double x = xb * i / n;
      const double f = std::pow(std::cosh(mu * x + c1), power);
      sum += f * ((i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2));
    }
    return sum * xb / n / 3;
  };
  const double strain = tbx / ea;
  const double l1 = integral(1), l2 = l1 - strain * integral(2), l3 = l2 + strain * strain * integral(3);
  const CableProperties<double> cable{w, ea};
  EXPECT_NEAR(MustEvaluate(tbx, xb, zb, SeriesOrder::kMassOnly, cable).unstrained_length_m, l1, 1e-9);
  EXPECT_NEAR(MustEvaluate(tbx, xb, zb, SeriesOrder::kMassAndElastic, cable).unstrained_length_m, l2, 1e-9);
  EXPECT_NEAR(MustEvaluate(tbx, xb, zb, SeriesOrder::kThirdOrder, cable).unstrained_length_m, l3, 1e-9);
  EXPECT_NEAR(MustEvaluate(tbx, xb, zb, SeriesOrder::kMassOnly, cable).tan_beta_a, std::sinh(c1), 1e-9);
  double c1_model = 0;
  ASSERT_EQ(IntegrationConstantC1(tbx, PlaneEndpoint<double>{xb, zb}, w, &c1_model), Status::kOk);
  EXPECT_NEAR(c1_model, c1, 1e-12);
}

TEST(CableModel, LinearizedRelationIsTheFirstOrderExpansion) {
  // (19)-(20): tan(beta) = zb/xb + mu L / 2 + O(mu^2); so tbz(20) and tbx tan(beta)(17) agree to O(nu^2).
  const double tbx = 20000.0, xb = 10.0, zb = 3.0;
  double tbz = 0;
  ASSERT_EQ(LinearizedVerticalForce(tbx, PlaneEndpoint<double>{xb, zb}, kCogiroD.weight_per_length_n_per_m, &tbz),
            Status::kOk);
  EXPECT_NEAR(tbz, zb / xb * tbx + 0.5 * 0.62784 * std::sqrt(xb * xb + zb * zb), 1e-9);
  const auto e = MustEvaluate(tbx, xb, zb, SeriesOrder::kMassOnly);
  const double nu = e.nu;
  EXPECT_NEAR(e.vertical_force_b_n, tbz, 5 * nu * nu * tbx);
}

TEST(CableModel, ElasticOnlyAndMasslessLengths) {
  double chord = 0, elastic = 0;
  ASSERT_EQ(MasslessLength(PlaneEndpoint<double>{6.0, -8.0}, &chord), Status::kOk);
  EXPECT_DOUBLE_EQ(chord, 10.0);
  ASSERT_EQ(ElasticOnlyLength(PlaneEndpoint<double>{6.0, -8.0}, 1000.0, 1e5, &elastic), Status::kOk);
  EXPECT_DOUBLE_EQ(elastic, 10.0 / 1.01);  // (32)
  EXPECT_EQ(ElasticOnlyLength(PlaneEndpoint<double>{6.0, -8.0}, 0.0, 1e5, &elastic), Status::kTensionNotPositive);
  double tau_min = 0;
  ASSERT_EQ(MinimumHorizontalForce(10.0, 0.62784, 0.01, &tau_min), Status::kOk);
  EXPECT_DOUBLE_EQ(tau_min, 0.62784 * 10.0 / 0.01);  // (25)
}

TEST(CableModel, MaximumTensionIsAtTheSteeperEnd) {
  // papers/001 (9): sqrt(H^2 + (V - w L)^2) when the far end is steeper, |tau_b| otherwise.
  double t = 0;
  ASSERT_EQ(MaximumTension(300.0, 100.0, 400.0, 1.0, &t), Status::kOk);
  EXPECT_DOUBLE_EQ(t, std::hypot(300.0, 100.0 - 400.0));
  ASSERT_EQ(MaximumTension(300.0, 400.0, 100.0, 1.0, &t), Status::kOk);
  EXPECT_DOUBLE_EQ(t, std::hypot(300.0, 400.0));
  const auto e = MustEvaluate(50.0, 20.0, -10.0, SeriesOrder::kMassOnly);
  EXPECT_NEAR(e.max_tension_n, 50.0 * std::sqrt(1 + e.tan_beta_a * e.tan_beta_a), 1e-9);
  EXPECT_GT(e.max_tension_n, e.tension_b_n);  // B below A: the top (A) carries the cable's weight
}

TEST(CableModelStatus, EachBadInputHasItsOwnCode) {
  CableEvaluation<float> out{};
  const PlaneEndpoint<float> ok_end{10.0f, 2.0f};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  auto eval = [&](float tbx, PlaneEndpoint<float> end, CableProperties<float> cable,
                  SeriesOrder order = SeriesOrder::kThirdOrder) { return Evaluate(tbx, end, cable, order, &out); };
  EXPECT_EQ(eval(100.0f, ok_end, kCogiro), Status::kOk);
  EXPECT_EQ(eval(100.0f, {0.0f, 2.0f}, kCogiro), Status::kSpanNotPositive);
  EXPECT_EQ(eval(100.0f, {-1.0f, 2.0f}, kCogiro), Status::kSpanNotPositive);
  EXPECT_EQ(eval(0.0f, ok_end, kCogiro), Status::kHorizontalForceNotPositive);
  EXPECT_EQ(eval(-5.0f, ok_end, kCogiro), Status::kHorizontalForceNotPositive);
  EXPECT_EQ(eval(100.0f, ok_end, {0.0f, 1e5f}), Status::kWeightNotPositive);
  EXPECT_EQ(eval(100.0f, ok_end, {-1.0f, 1e5f}), Status::kWeightNotPositive);
  EXPECT_EQ(eval(100.0f, ok_end, {0.6f, 0.0f}), Status::kStiffnessNotPositive);
  EXPECT_EQ(eval(nan, ok_end, kCogiro), Status::kNotFinite);
  EXPECT_EQ(eval(inf, ok_end, kCogiro), Status::kNotFinite);
  EXPECT_EQ(eval(100.0f, {nan, 2.0f}, kCogiro), Status::kNotFinite);
  EXPECT_EQ(eval(100.0f, {10.0f, -inf}, kCogiro), Status::kNotFinite);
  EXPECT_EQ(eval(100.0f, ok_end, {nan, 1e5f}), Status::kNotFinite);
  EXPECT_EQ(eval(100.0f, ok_end, {0.6f, inf}), Status::kNotFinite);
  EXPECT_EQ(eval(0.1f, {30.0f, 2.0f}, kCogiro), Status::kTooSlack);      // nu = 188
  EXPECT_EQ(eval(1e-30f, ok_end, kCogiro), Status::kTooSlack);           // nu would overflow float
  EXPECT_EQ(eval(100.0f, {1e-38f, 10.0f}, kCogiro), Status::kOverflow);  // zb / xb = 1e39
  EXPECT_EQ(eval(3e5f, ok_end, kCogiro), Status::kStrainTooLarge);       // tension > EA0
  EXPECT_EQ(eval(100.0f, ok_end, kCogiro, static_cast<SeriesOrder>(4)), Status::kInvalidOrder);
  EXPECT_EQ(Evaluate(100.0f, ok_end, kCogiro, SeriesOrder::kThirdOrder, static_cast<CableEvaluation<float>*>(nullptr)),
            Status::kNullOutput);
}

// The two validity limits at their edges: nu = kMaxNu (50) is still evaluated, the next float below that
// tbx is too slack; eta = 1 exactly is refused, the next EA0 above it is not.
TEST(CableModelStatus, ValidityLimitsAtTheirEdges) {
  CableEvaluation<float> out{};
  const CableProperties<float> light{1.0f, 1e20f};  // w xb = 50 N and no strain to speak of
  EXPECT_EQ(Evaluate(1.0f, PlaneEndpoint<float>{50.0f, 0.0f}, light, SeriesOrder::kThirdOrder, &out), Status::kOk);
  EXPECT_FLOAT_EQ(out.nu, 50.0f);
  EXPECT_EQ(
      Evaluate(std::nextafter(1.0f, 0.0f), PlaneEndpoint<float>{50.0f, 0.0f}, light, SeriesOrder::kThirdOrder, &out),
      Status::kTooSlack);

  // The maximum tension does not depend on EA0 (it comes from tbx and the end slopes), so EA0 can be set to
  // exactly that tension: eta = 1.
  const PlaneEndpoint<double> end{10.0, 2.0};
  CableEvaluation<double> e{};
  ASSERT_EQ(Evaluate(1000.0, end, CableProperties<double>{0.62784, 1e12}, SeriesOrder::kThirdOrder, &e), Status::kOk);
  const double max_tension = e.max_tension_n;
  EXPECT_EQ(Evaluate(1000.0, end, CableProperties<double>{0.62784, max_tension}, SeriesOrder::kThirdOrder, &e),
            Status::kStrainTooLarge);
  ASSERT_EQ(Evaluate(1000.0, end, CableProperties<double>{0.62784, std::nextafter(max_tension, 1e300)},
                     SeriesOrder::kThirdOrder, &e),
            Status::kOk);
  EXPECT_LT(e.eta, 1.0);
}

// A span of two sub-normal steps (2 x 1.4e-45 m) with tbx / EA0 = 0.6 on a level cable: order 2's
// (strain / 2) xb rounds 0.6 steps up to 1, times (1 + C sigma) = 2 is the whole span, so L0 = xb - 2 steps = 0:
// refused (kOverflow: the float cannot hold this L0). With 0.4 the same product rounds 0.4 steps down to
// 0 and L0 is the span itself. Hand-derived from (31)'s order-2 form in UnstrainedLengthFromSagTerms.
TEST(CableModelStatus, ASpanThatRoundsTheUnstrainedLengthToZeroIsRefused) {
  const float two_steps = 2.0f * std::numeric_limits<float>::denorm_min();
  const CableProperties<float> unit{1.0f, 1.0f};
  CableEvaluation<float> out{};
  ASSERT_EQ(Evaluate(0.4f, PlaneEndpoint<float>{two_steps, 0.0f}, unit, SeriesOrder::kMassAndElastic, &out),
            Status::kOk);
  EXPECT_EQ(out.unstrained_length_m, two_steps);
  EXPECT_EQ(Evaluate(0.6f, PlaneEndpoint<float>{two_steps, 0.0f}, unit, SeriesOrder::kMassAndElastic, &out),
            Status::kOverflow);
}

TEST(CableModelStatus, OutputUntouchedOnError) {
  float length = 42.0f;
  EXPECT_EQ(UnstrainedLength(-1.0f, PlaneEndpoint<float>{1.0f, 1.0f}, kCogiro, SeriesOrder::kMassOnly, &length),
            Status::kHorizontalForceNotPositive);
  EXPECT_EQ(length, 42.0f);
}

TEST(CableModelStatus, NoNanOrInfinityEscapesForExtremeButValidInputs) {
  // Large sag (nu near the limit), nearly vertical cables, huge and tiny forces: either kOk with finite
  // outputs or an error status.
  const float spans[] = {1e-6f, 1e-3f, 0.1f, 1.0f, 30.0f, 1000.0f, 1e6f};
  const float heights[] = {-1e6f, -15.0f, -1e-3f, 0.0f, 1e-3f, 15.0f, 1e6f};
  const float forces[] = {1e-20f, 1e-3f, 1.0f, 10.0f, 1e4f, 1e10f, 1e30f};
  for (float xb : spans) {
    for (float zb : heights) {
      for (float tbx : forces) {
        for (int order = 1; order <= 3; ++order) {
          CableEvaluation<float> e{};
          const Status s = Evaluate(tbx, PlaneEndpoint<float>{xb, zb}, kCogiro, static_cast<SeriesOrder>(order), &e);
          if (s == Status::kOk) {
            EXPECT_TRUE(std::isfinite(e.unstrained_length_m) && std::isfinite(e.tan_beta_a) &&
                        std::isfinite(e.tan_beta_b) && std::isfinite(e.eta) && e.unstrained_length_m > 0)
                << tbx << " " << xb << " " << zb;
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace cdpr::cable
