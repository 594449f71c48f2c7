// The accuracy promise of the float cable model (docs/cable_model_numerics.md), checked on a seeded sweep of the
// envelope against the literal formulas (15), (17), (31) of papers/000 evaluated in __float128: an independent oracle,
// since the float code evaluates a different (reformulated) expression of the same quantities.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cable/catenary.h"
#include "cable_reference/envelope.h"
#include "cable_reference/float128_math.h"
#include "cable_reference/literal_catenary.h"
#include "cable_reference/worst_error.h"
#include "gtest/gtest.h"

namespace cdpr::cable {
namespace {

using cable_reference::EnvelopePoint;
using cable_reference::EnvelopeSampler;
using cable_reference::Quad;
using cable_reference::SteelCable;

constexpr int kPointsPerCable = 60000;  // two cables: 120000 points, each at three orders

double LengthBound(double length_m) { return 4e-6 + 2e-7 * length_m; }
double SlopeBound(double tan_beta) { return 2e-6 * (1.0 + std::fabs(tan_beta)); }

using Worst = cable_reference::WorstError;

class CableAccuracy : public ::testing::TestWithParam<SteelCable> {};

TEST_P(CableAccuracy, FloatModelMeetsTheBoundsOverTheEnvelope) {
  const SteelCable cable = GetParam();
  const CableProperties<float> props{cable.weight_per_length_n_per_m, cable.axial_stiffness_n};
  EnvelopeSampler sampler(0xCAB1E + static_cast<unsigned>(cable.name[0]));
  Worst length[3], tan_b, tan_a;
  int evaluated = 0, strain_too_large = 0;
  for (int i = 0; i < kPointsPerCable; ++i) {
    const EnvelopePoint p = sampler.Next();
    for (int order = 1; order <= 3; ++order) {
      CableEvaluation<float> got{};
      const Status s = Evaluate(p.horizontal_force_n, PlaneEndpoint<float>{p.span_m, p.height_m}, props,
                                static_cast<SeriesOrder>(order), &got);
      const auto ref =
          literal::Evaluate<Quad>(p.horizontal_force_n, p.span_m, p.height_m, Quad(cable.weight_per_length_n_per_m),
                                  Quad(cable.axial_stiffness_n), static_cast<SeriesOrder>(order));
      if (double(ref.eta) >= 1.0) {
        // The series is meaningless there; the model must say so rather than return a number.
        EXPECT_EQ(s, Status::kStrainTooLarge) << p.horizontal_force_n << " " << p.span_m << " " << p.height_m;
        ++strain_too_large;
        continue;
      }
      ASSERT_EQ(s, Status::kOk) << Name(s) << " at tbx=" << p.horizontal_force_n << " xb=" << p.span_m
                                << " zb=" << p.height_m;
      ++evaluated;
      const double ref_length = double(ref.unstrained_length_m);
      length[order - 1].Update(std::fabs(double(got.unstrained_length_m) - ref_length), LengthBound(ref_length), p);
      if (order == 3) {
        tan_b.Update(std::fabs(double(got.tan_beta_b) - double(ref.tan_beta_b)), SlopeBound(double(ref.tan_beta_b)), p);
        tan_a.Update(std::fabs(double(got.tan_beta_a) - double(ref.tan_beta_a)), SlopeBound(double(ref.tan_beta_a)), p);
        EXPECT_NEAR(got.nu, double(ref.nu), 2e-7 * double(ref.nu));
        EXPECT_NEAR(got.eta, double(ref.eta), 4e-7 * double(ref.eta));
      }
    }
  }
  for (int order = 1; order <= 3; ++order) {
    const Worst& w = length[order - 1];
    std::printf("[%s] L0 order %d: max |error| %.3g m, max error/bound %.3f (tbx=%g xb=%g zb=%g)\n", cable.name, order,
                w.error, w.ratio_to_bound, w.at.horizontal_force_n, w.at.span_m, w.at.height_m);
    EXPECT_LE(w.ratio_to_bound, 1.0) << "order " << order;
  }
  std::printf("[%s] tan(beta_b): max |error| %.3g, max error/bound %.3f\n", cable.name, tan_b.error,
              tan_b.ratio_to_bound);
  std::printf("[%s] tan(beta_a): max |error| %.3g, max error/bound %.3f\n", cable.name, tan_a.error,
              tan_a.ratio_to_bound);
  std::printf("[%s] %d evaluations checked, %d with eta >= 1 rejected\n", cable.name, evaluated, strain_too_large);
  EXPECT_LE(tan_b.ratio_to_bound, 1.0);
  EXPECT_LE(tan_a.ratio_to_bound, 1.0);
  EXPECT_GT(evaluated, 3 * kPointsPerCable * 9 / 10);
}

// What not to do: the same formulas transcribed literally in float miss the bound by orders of magnitude.
// This pins the reason the reformulation exists; if it ever stops failing, the oracle itself is suspect.
TEST_P(CableAccuracy, LiteralFloatTranscriptionFailsTheBound) {
  const SteelCable cable = GetParam();
  EnvelopeSampler sampler(0x11E7A1);
  std::vector<double> errors;
  int not_finite = 0;
  for (int i = 0; i < 20000; ++i) {
    const EnvelopePoint p = sampler.Next();
    const auto ref =
        literal::Evaluate<Quad>(p.horizontal_force_n, p.span_m, p.height_m, Quad(cable.weight_per_length_n_per_m),
                                Quad(cable.axial_stiffness_n), SeriesOrder::kThirdOrder);
    if (double(ref.eta) >= 1.0) continue;
    const auto lit =
        literal::Evaluate<float>(p.horizontal_force_n, p.span_m, p.height_m, cable.weight_per_length_n_per_m,
                                 cable.axial_stiffness_n, SeriesOrder::kThirdOrder);
    const double e = std::fabs(double(lit.unstrained_length_m) - double(ref.unstrained_length_m));
    if (std::isfinite(e)) {
      errors.push_back(e);
    } else {
      ++not_finite;
    }
  }
  std::sort(errors.begin(), errors.end());
  const double median = errors[errors.size() / 2];
  const double worst = errors.back();
  std::printf("[%s] literal float L0 order 3: median |error| %.3g m, worst finite %.3g m, %d NaN/inf of %zu\n",
              cable.name, median, worst, not_finite, errors.size() + not_finite);
  EXPECT_GT(median, 100 * LengthBound(1.0));
}

INSTANTIATE_TEST_SUITE_P(SteelCables, CableAccuracy,
                         ::testing::Values(cable_reference::kCogiroCable, cable_reference::kCameraRobotCable),
                         [](const ::testing::TestParamInfo<SteelCable>& param_info) {
                           return std::string(param_info.param.name);
                         });

// The reformulation is an identity, not an approximation: in long double it agrees with the literal formulas
// in __float128 to long double precision (where the literal ones do not cancel catastrophically in quad).
TEST(CableReformulation, AgreesWithLiteralFormulasInHigherPrecision) {
  EnvelopeSampler sampler(7);
  const CableProperties<long double> props{0.62784L, 35e9L * 8.2051e-6L};
  double worst_rel = 0.0;
  for (int i = 0; i < 5000; ++i) {
    const EnvelopePoint p = sampler.Next();
    CableEvaluation<long double> got;
    if (Evaluate<long double>(p.horizontal_force_n, PlaneEndpoint<long double>{p.span_m, p.height_m}, props,
                              SeriesOrder::kThirdOrder, &got) != Status::kOk) {
      continue;
    }
    const auto ref = literal::Evaluate<Quad>(p.horizontal_force_n, p.span_m, p.height_m, Quad(0.62784L),
                                             Quad(35e9L * 8.2051e-6L), SeriesOrder::kThirdOrder);
    const double rel =
        std::fabs(double((Quad(got.unstrained_length_m) - ref.unstrained_length_m) / ref.unstrained_length_m));
    worst_rel = std::max(worst_rel, rel);
  }
  std::printf("long double reformulation vs quad literal: worst relative L0 difference %.3g\n", worst_rel);
  EXPECT_LT(worst_rel, 1e-15);
}

}  // namespace
}  // namespace cdpr::cable
