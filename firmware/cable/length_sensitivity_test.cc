// dL0/dtbx and the midpoint length change against the length (31) of papers/000 in long double: central
// differences of it for the derivative, and the difference of two lengths for the change, over the accuracy
// envelope of both steel cables (tests/support/public/cable_reference/envelope.h). The reference length is
// Evaluate's reformulation (cable_accuracy_test checks it against the literal formulas in quad). Not the
// literal (31) itself: even in quad it leaves too few digits in a central difference of a near-vertical,
// nearly sagless cable (dL0/dtbx ~ 1e-16 m/N). Not Evaluate in quad: under -std=c++17
// std::numeric_limits<__float128> is not specialised, so sag_terms.h takes its float-length series there.
#include "cable/length_sensitivity.h"

#include <cmath>
#include <limits>

#include "cable/catenary.h"
#include "cable_reference/envelope.h"
#include "cable_reference/float128_math.h"
#include "cable_reference/literal_catenary.h"
#include "gtest/gtest.h"

namespace cdpr::cable {
namespace {

using cable_reference::EnvelopePoint;
using cable_reference::EnvelopeSampler;
using cable_reference::SteelCable;

constexpr SeriesOrder kOrders[] = {SeriesOrder::kMassOnly, SeriesOrder::kMassAndElastic, SeriesOrder::kThirdOrder};
constexpr SteelCable kCables[] = {cable_reference::kCogiroCable, cable_reference::kCameraRobotCable};

using Long = long double;

Long ReferenceLength(Long tbx, const EnvelopePoint& p, const SteelCable& c, SeriesOrder order) {
  CableEvaluation<Long> e{};
  EXPECT_EQ(Evaluate<Long>(tbx, PlaneEndpoint<Long>{p.span_m, p.height_m},
                           CableProperties<Long>{c.weight_per_length_n_per_m, c.axial_stiffness_n}, order, &e),
            Status::kOk);
  return e.unstrained_length_m;
}

// Points where (31) means something for a steel cable: Evaluate accepts them with eta below 5 % (a steep
// cable at 20 kN of tbx in the envelope carries more than EA0, where the series diverges and every entry
// says kStrainTooLarge; near there its terms cancel and float keeps fewer digits of the derivative).
bool InSeriesDomain(double tbx, const EnvelopePoint& p, const SteelCable& c) {
  CableEvaluation<double> e{};
  return Evaluate<double>(tbx, PlaneEndpoint<double>{p.span_m, p.height_m},
                          CableProperties<double>{c.weight_per_length_n_per_m, c.axial_stiffness_n},
                          SeriesOrder::kThirdOrder, &e) == Status::kOk &&
         e.eta < 0.05;
}

// Central difference with a step of 1e-6 tbx: truncation ~1e-12 relative; rounding ~1e-13 L0 / tbx, which
// is all of a near-vertical cable's dL0/dtbx (see SlopeTolerance).
Long ReferenceSlope(Long tbx, const EnvelopePoint& p, const SteelCable& c, SeriesOrder order) {
  const Long step = tbx * Long(1e-6);
  return (ReferenceLength(tbx + step, p, c, order) - ReferenceLength(tbx - step, p, c, order)) / (2 * step);
}

// Out of line: inlined at -O2, GCC 12 was seen handing the double-precision draw on in place of the float
// member when the member is converted back to double, so the double and quad evaluations saw other inputs.
[[gnu::noinline]] EnvelopePoint NextPoint(EnvelopeSampler& sampler) { return sampler.Next(); }

template <typename T>
CableProperties<T> PropertiesOf(const SteelCable& c) {
  return CableProperties<T>{T(c.weight_per_length_n_per_m), T(c.axial_stiffness_n)};
}

TEST(LengthSensitivity, MatchesTheDerivativeOfTheLength) {
  double worst_float = 0.0;
  double worst_double = 0.0;
  int skipped = 0;
  for (const SteelCable& cable : kCables) {
    EnvelopeSampler sampler(20260412);
    for (int i = 0; i < 4000; ++i) {
      const EnvelopePoint p = NextPoint(sampler);
      if (!InSeriesDomain(p.horizontal_force_n, p, cable)) {
        ++skipped;
        continue;
      }
      for (SeriesOrder order : kOrders) {
        const double reference = static_cast<double>(ReferenceSlope(p.horizontal_force_n, p, cable, order));
        LengthSensitivity<float> f{};
        LengthSensitivity<double> d{};
        ASSERT_EQ(EvaluateLengthSensitivity(p.horizontal_force_n, PlaneEndpoint<float>{p.span_m, p.height_m},
                                            PropertiesOf<float>(cable), order, &f),
                  Status::kOk);
        ASSERT_EQ(EvaluateLengthSensitivity(double(p.horizontal_force_n), PlaneEndpoint<double>{p.span_m, p.height_m},
                                            PropertiesOf<double>(cable), order, &d),
                  Status::kOk);
        // The reference's rounding, in relative terms; a change of 1e-12 L0 over a 100 % change of tbx.
        const double floor = 1e-12 * double(ReferenceLength(p.horizontal_force_n, p, cable, order)) /
                             p.horizontal_force_n / std::fabs(reference);
        const double rel_float =
            std::fmax(0.0, std::fabs(f.length_per_force_m_per_n - reference) / std::fabs(reference) - floor);
        const double rel_double =
            std::fmax(0.0, std::fabs(d.length_per_force_m_per_n - reference) / std::fabs(reference) - floor);
        worst_float = std::fmax(worst_float, rel_float);
        worst_double = std::fmax(worst_double, rel_double);
        ASSERT_LT(rel_float, 2e-6) << cable.name << " tbx " << p.horizontal_force_n << " xb " << p.span_m << " zb "
                                   << p.height_m << " order " << int(order) << " reference " << reference;
        ASSERT_LT(rel_double, 1e-10) << cable.name << " tbx " << p.horizontal_force_n << " xb " << p.span_m << " zb "
                                     << p.height_m << " order " << int(order) << " reference " << reference
                                     << " double " << d.length_per_force_m_per_n;
      }
    }
  }
  EXPECT_LT(skipped, 1200) << "most of the envelope is inside the series' domain";
  std::printf("dL0/dtbx worst relative error: float %.3g, double %.3g (%d of 8000 points outside (31))\n", worst_float,
              worst_double, skipped);
}

// A second oracle that shares nothing with Evaluate: central differences of the literal (15), (17), (31) of
// papers/000 in __float128 (cable/literal_catenary.h), where they keep enough digits. Which points those are is
// decided by the oracle alone: the difference with steps 1e-9 and 1e-10 tbx must agree within 1e-13 (the
// truncation is ~1e-18 and ~1e-20 relative; a disagreement is the literal formulas' cancellation).
TEST(LengthSensitivity, MatchesCentralDifferencesOfTheLiteralFormulasInQuad) {
  using cable_reference::Quad;
  int compared = 0, in_domain = 0;
  double worst = 0.0;
  for (const SteelCable& cable : kCables) {
    EnvelopeSampler sampler(424242);
    const Quad w = Quad(cable.weight_per_length_n_per_m), ea = Quad(cable.axial_stiffness_n);
    for (int i = 0; i < 1000; ++i) {
      const EnvelopePoint p = NextPoint(sampler);
      if (!InSeriesDomain(p.horizontal_force_n, p, cable)) continue;
      ++in_domain;
      for (SeriesOrder order : kOrders) {
        const auto length = [&](Quad tbx) {
          return literal::Evaluate<Quad>(tbx, Quad(p.span_m), Quad(p.height_m), w, ea, order).unstrained_length_m;
        };
        const Quad tbx = Quad(p.horizontal_force_n);
        const auto slope = [&](Quad relative_step) {
          const Quad step = tbx * relative_step;
          return (length(tbx + step) - length(tbx - step)) / (2 * step);
        };
        const Quad coarse = slope(Quad(1e-9)), fine = slope(Quad(1e-10));
        const Quad spread = (coarse - fine) / fine;
        if (!(spread < Quad(1e-13) && spread > Quad(-1e-13))) continue;
        LengthSensitivity<double> d{};
        ASSERT_EQ(EvaluateLengthSensitivity(double(p.horizontal_force_n), PlaneEndpoint<double>{p.span_m, p.height_m},
                                            PropertiesOf<double>(cable), order, &d),
                  Status::kOk);
        const double rel = std::fabs(double((Quad(d.length_per_force_m_per_n) - fine) / fine));
        worst = std::fmax(worst, rel);
        ++compared;
        ASSERT_LT(rel, 1e-10) << cable.name << " tbx " << p.horizontal_force_n << " xb " << p.span_m << " zb "
                              << p.height_m << " order " << int(order);
      }
    }
  }
  // Most points have a well-conditioned literal difference; the rest are the near-vertical sagless cables.
  EXPECT_GT(compared, 2 * in_domain) << "of " << 3 * in_domain;
  std::printf("dL0/dtbx against the quad literal formulas: %d of %d comparisons made, worst relative %.3g\n", compared,
              3 * in_domain, worst);
}

TEST(LengthSensitivity, NuAndEtaAreThoseOfEvaluate) {
  const PlaneEndpoint<double> end{12.0, -4.0};
  const CableProperties<double> cable = PropertiesOf<double>(cable_reference::kCogiroCable);
  LengthSensitivity<double> s{};
  CableEvaluation<double> e{};
  ASSERT_EQ(EvaluateLengthSensitivity(800.0, end, cable, SeriesOrder::kThirdOrder, &s), Status::kOk);
  ASSERT_EQ(Evaluate(800.0, end, cable, SeriesOrder::kThirdOrder, &e), Status::kOk);
  EXPECT_NEAR(s.nu, cable.weight_per_length_n_per_m * 12.0 / 800.0, 1e-15);
  EXPECT_NEAR(s.eta, e.eta, 1e-15);
}

// The midpoint change against the quad difference of two lengths: within the returned estimate of
// the truncation error plus the float rounding of the change itself.
template <typename T>
void CheckChanges(double rounding_relative, double rounding_absolute_m) {
  double worst_ratio = 0.0;  // actual error over the estimate, where the estimate is above the rounding
  int skipped = 0;
  for (const SteelCable& cable : kCables) {
    EnvelopeSampler sampler(77);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> ratio(-0.3, 0.3);
    for (int i = 0; i < 4000; ++i) {
      const EnvelopePoint p = NextPoint(sampler);
      const T from = T(p.horizontal_force_n);
      const T to = T(double(p.horizontal_force_n) * (1.0 + ratio(rng)));
      if (!InSeriesDomain(double(from), p, cable) || !InSeriesDomain(double(to), p, cable)) {
        ++skipped;
        continue;
      }
      for (SeriesOrder order : kOrders) {
        LengthChange<T> change{};
        const Status s = UnstrainedLengthChange(from, to, PlaneEndpoint<T>{T(p.span_m), T(p.height_m)},
                                                PropertiesOf<T>(cable), order, &change);
        ASSERT_EQ(s, Status::kOk) << Name(s) << " tbx " << from << " -> " << to << " xb " << p.span_m;
        const double exact = static_cast<double>(ReferenceLength(Long(to), p, cable, order) -
                                                 ReferenceLength(Long(from), p, cable, order));
        const double error = std::fabs(double(change.change_m) - exact);
        const double rounding = rounding_relative * std::fabs(exact) + rounding_absolute_m;
        ASSERT_LE(error, double(change.error_estimate_m) + rounding)
            << cable.name << " tbx " << from << " -> " << to << " xb " << p.span_m << " zb " << p.height_m << " order "
            << int(order) << " change " << exact << " estimate " << change.error_estimate_m;
        if (change.error_estimate_m > 10 * rounding && std::isfinite(change.error_estimate_m))
          worst_ratio = std::fmax(worst_ratio, error / change.error_estimate_m);
      }
    }
  }
  EXPECT_LT(skipped, 1200) << "most of the envelope is inside the series' domain";
  std::printf("midpoint change: worst error / estimate %.3g (%d of 8000 points outside (31))\n", worst_ratio, skipped);
}

TEST(UnstrainedLengthChange, IsWithinItsEstimateInDouble) { CheckChanges<double>(1e-9, 1e-12); }

TEST(UnstrainedLengthChange, IsWithinItsEstimateInFloat) { CheckChanges<float>(4e-6, 2e-9); }

TEST(UnstrainedLengthChange, TheEstimateIsSmallWhereTheWinchWorks) {
  // CoGiRo, 10 m span, 1350 N planned and 5 % more measured: the estimate is below a micrometre.
  LengthChange<float> change{};
  ASSERT_EQ(
      UnstrainedLengthChange(1350.0f, 1417.5f, PlaneEndpoint<float>{9.0f, -4.3f},
                             PropertiesOf<float>(cable_reference::kCogiroCable), SeriesOrder::kThirdOrder, &change),
      Status::kOk);
  EXPECT_LT(change.error_estimate_m, 1e-6f);
  EXPECT_LT(change.change_m, 0.0f);  // tighter: shorter
}

TEST(UnstrainedLengthChange, NoChangeIsExactlyZero) {
  LengthChange<float> change{};
  ASSERT_EQ(
      UnstrainedLengthChange(500.0f, 500.0f, PlaneEndpoint<float>{9.0f, 3.0f},
                             PropertiesOf<float>(cable_reference::kCogiroCable), SeriesOrder::kThirdOrder, &change),
      Status::kOk);
  EXPECT_EQ(change.change_m, 0.0f);
  EXPECT_EQ(change.error_estimate_m, 0.0f);
}

TEST(UnstrainedLengthChange, BadInputGetsTheStatusEvaluateGives) {
  const CableProperties<float> cable = PropertiesOf<float>(cable_reference::kCogiroCable);
  const PlaneEndpoint<float> end{9.0f, 3.0f};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  LengthChange<float> change{1.0f, 2.0f};
  EXPECT_EQ(UnstrainedLengthChange(nan, 500.0f, end, cable, SeriesOrder::kThirdOrder, &change), Status::kNotFinite);
  EXPECT_EQ(UnstrainedLengthChange(500.0f, -1.0f, end, cable, SeriesOrder::kThirdOrder, &change),
            Status::kHorizontalForceNotPositive);
  EXPECT_EQ(UnstrainedLengthChange(500.0f, 0.01f, end, cable, SeriesOrder::kThirdOrder, &change), Status::kTooSlack);
  EXPECT_EQ(UnstrainedLengthChange(500.0f, 600.0f, PlaneEndpoint<float>{0.0f, 3.0f}, cable, SeriesOrder::kThirdOrder,
                                   &change),
            Status::kSpanNotPositive);
  EXPECT_EQ(UnstrainedLengthChange(500.0f, 600.0f, end, cable, static_cast<SeriesOrder>(4), &change),
            Status::kInvalidOrder);
  // A force whose tension reaches EA0: (30) diverges, as Evaluate says.
  CableEvaluation<float> e{};
  EXPECT_EQ(Evaluate(3e5f, end, cable, SeriesOrder::kThirdOrder, &e), Status::kStrainTooLarge);
  EXPECT_EQ(UnstrainedLengthChange(500.0f, 3e5f, end, cable, SeriesOrder::kThirdOrder, &change),
            Status::kStrainTooLarge);
  EXPECT_EQ(UnstrainedLengthChange(500.0f, 600.0f, end, cable, SeriesOrder::kThirdOrder,
                                   static_cast<LengthChange<float>*>(nullptr)),
            Status::kNullOutput);
  EXPECT_EQ(change.change_m, 1.0f);  // untouched by every failure
  EXPECT_EQ(change.error_estimate_m, 2.0f);
  LengthSensitivity<float> s{};
  EXPECT_EQ(EvaluateLengthSensitivity(-5.0f, end, cable, SeriesOrder::kThirdOrder, &s),
            Status::kHorizontalForceNotPositive);
}

}  // namespace
}  // namespace cdpr::cable
