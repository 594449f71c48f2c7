// The precision promise of the fixed-point cable model on a seeded sweep of the same envelopes and point
// counts as cable_accuracy_test, drawn with other seeds (held out: nothing in the model was tuned on them),
// against the literal formulas (15), (17), (31) of papers/000 in __float128, at the quantized inputs (the
// model's arithmetic) and, for L0, at the caller's float inputs (what a caller gets, quantization included).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "cable_fixed/fixed_catenary.h"
#include "cable_reference/envelope.h"
#include "cable_reference/fixed_inputs.h"
#include "cable_reference/float128_math.h"
#include "cable_reference/literal_catenary.h"
#include "cable_reference/worst_error.h"
#include "gtest/gtest.h"

namespace cdpr::cable_fixed {
namespace {

using cable_reference::EnvelopePoint;
using cable_reference::EnvelopeSampler;
using cable_reference::FromQ;
using cable_reference::Quad;
using cable_reference::SteelCable;

constexpr int kPointsPerCable = 60000;  // two cables: 120000 points, each at three orders

// The promise of fixed_catenary.h.
double LengthBound(double length_m) { return 10e-6 + 1e-6 * length_m; }
double SlopeBound(double tan_beta) { return 1e-5 * (1.0 + std::fabs(tan_beta)); }
// nu and eta: the budget of docs/cable_model_numerics.md, section 8.3.
double NuBound(double nu) { return 0x1p-28 + 0x1p-27 * nu; }
double EtaBound(double eta) { return 1e-7 + 2e-7 * eta; }

using Worst = cable_reference::WorstError;

cable::literal::LiteralEvaluation<Quad> Reference(const cable_reference::FixedPoint& f, const CableProperties& c,
                                                  SeriesOrder order) {
  return cable::literal::Evaluate<Quad>(FromQ(f.horizontal_force_q16, kForceBits), FromQ(f.end.span_q20, kLengthBits),
                                        FromQ(f.end.height_q20, kLengthBits),
                                        FromQ(c.weight_per_length_q24, kWeightBits), Quad(c.axial_stiffness_n), order);
}

class FixedAccuracy : public ::testing::TestWithParam<SteelCable> {};

TEST_P(FixedAccuracy, FixedModelMeetsTheBoundsOverTheEnvelope) {
  const SteelCable cable = GetParam();
  const CableProperties props = cable_reference::ToFixed(cable);
  EnvelopeSampler sampler(0xF1ED0 + static_cast<unsigned>(cable.name[0]));
  Worst length[3], caller_length[3], tan_b, tan_a, nu, eta;
  int evaluated = 0, refused = 0;
  for (int i = 0; i < kPointsPerCable; ++i) {
    const EnvelopePoint p = sampler.Next();
    const cable_reference::FixedPoint f = cable_reference::ToFixed(p);
    for (int order = 1; order <= 3; ++order) {
      CableEvaluation got{};
      const Status s = Evaluate(f.horizontal_force_q16, f.end, props, static_cast<SeriesOrder>(order), &got);
      const auto ref = Reference(f, props, static_cast<SeriesOrder>(order));
      bool near_edge = false;
      const Status expected = cable_reference::ExpectedFixedStatus(ref.nu, ref.eta, &near_edge);
      if (near_edge) continue;
      ASSERT_EQ(s, expected) << cable::Name(s) << " at tbx=" << p.horizontal_force_n << " xb=" << p.span_m
                             << " zb=" << p.height_m;
      if (s != Status::kOk) {
        ++refused;
        continue;
      }
      ++evaluated;
      const double ref_length = double(ref.unstrained_length_m);
      const double got_length = std::ldexp(got.unstrained_length_q20, -kLengthBits);
      length[order - 1].Update(std::fabs(got_length - ref_length), LengthBound(ref_length), p);
      const double caller_ref =
          double(cable::literal::Evaluate<Quad>(Quad(p.horizontal_force_n), Quad(p.span_m), Quad(p.height_m),
                                                Quad(cable.weight_per_length_n_per_m), Quad(cable.axial_stiffness_n),
                                                static_cast<SeriesOrder>(order))
                     .unstrained_length_m);
      caller_length[order - 1].Update(std::fabs(got_length - caller_ref), LengthBound(caller_ref), p);
      if (order == 3) {
        tan_b.Update(std::fabs(std::ldexp(got.tan_beta_b_q22, -kSlopeBits) - double(ref.tan_beta_b)),
                     SlopeBound(double(ref.tan_beta_b)), p);
        tan_a.Update(std::fabs(std::ldexp(got.tan_beta_a_q22, -kSlopeBits) - double(ref.tan_beta_a)),
                     SlopeBound(double(ref.tan_beta_a)), p);
        nu.Update(std::fabs(std::ldexp(got.nu_q28, -kNuBits) - double(ref.nu)), NuBound(double(ref.nu)), p);
        eta.Update(std::fabs(std::ldexp(got.eta_q31, -kEtaBits) - double(ref.eta)), EtaBound(double(ref.eta)), p);
      }
    }
  }
  for (int order = 1; order <= 3; ++order) {
    const Worst& w = length[order - 1];
    std::printf("[%s] fixed L0 order %d: max |error| %.3g m, max error/bound %.3f (tbx=%g xb=%g zb=%g)\n", cable.name,
                order, w.error, w.ratio_to_bound, w.at.horizontal_force_n, w.at.span_m, w.at.height_m);
    EXPECT_LE(w.ratio_to_bound, 1.0) << "order " << order;
    const Worst& c = caller_length[order - 1];
    std::printf(
        "[%s] fixed L0 order %d at the caller's inputs: max |error| %.3g m, max error/bound %.3f "
        "(tbx=%g xb=%g zb=%g)\n",
        cable.name, order, c.error, c.ratio_to_bound, c.at.horizontal_force_n, c.at.span_m, c.at.height_m);
    EXPECT_LE(c.ratio_to_bound, 1.0) << "order " << order;
  }
  std::printf("[%s] fixed tan(beta_b): max |error| %.3g, max error/bound %.3f (tbx=%g xb=%g zb=%g)\n", cable.name,
              tan_b.error, tan_b.ratio_to_bound, tan_b.at.horizontal_force_n, tan_b.at.span_m, tan_b.at.height_m);
  std::printf("[%s] fixed tan(beta_a): max |error| %.3g, max error/bound %.3f\n", cable.name, tan_a.error,
              tan_a.ratio_to_bound);
  std::printf(
      "[%s] fixed nu: max |error| %.3g, max error/bound %.3f; eta: max |error| %.3g, max error/bound %.3f "
      "(tbx=%g xb=%g zb=%g)\n",
      cable.name, nu.error, nu.ratio_to_bound, eta.error, eta.ratio_to_bound, eta.at.horizontal_force_n, eta.at.span_m,
      eta.at.height_m);
  std::printf("[%s] %d evaluations checked, %d beyond nu < 4 or eta <= 1/8 refused\n", cable.name, evaluated, refused);
  EXPECT_LE(tan_b.ratio_to_bound, 1.0);
  EXPECT_LE(tan_a.ratio_to_bound, 1.0);
  EXPECT_LE(nu.ratio_to_bound, 1.0);
  EXPECT_LE(eta.ratio_to_bound, 1.0);
  EXPECT_GT(evaluated, 3 * kPointsPerCable * 7 / 10);  // the half-stiff cable: 78 % within the limits
}

// The feedback correction: L0(to) - L0(from) within the sum of the two lengths' bounds, for force changes of
// up to +-20 % (a measured tension against the planned one).
TEST_P(FixedAccuracy, LengthChangeWithinTheSumOfTheLengthBounds) {
  const SteelCable cable = GetParam();
  const CableProperties props = cable_reference::ToFixed(cable);
  EnvelopeSampler sampler(0xDE17A + static_cast<unsigned>(cable.name[0]));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ratio(0.8, 1.2);
  Worst change;
  int checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const EnvelopePoint p = sampler.Next();
    const cable_reference::FixedPoint from = cable_reference::ToFixed(p);
    cable_reference::FixedPoint to = from;
    to.horizontal_force_q16 = cable_reference::ToQ(std::min(20000.0, p.horizontal_force_n * ratio(rng)), kForceBits);
    const auto ref_from = Reference(from, props, SeriesOrder::kThirdOrder);
    const auto ref_to = Reference(to, props, SeriesOrder::kThirdOrder);
    LengthChange got{};
    const Status s = UnstrainedLengthChange(from.horizontal_force_q16, to.horizontal_force_q16, from.end, props,
                                            SeriesOrder::kThirdOrder, &got);
    bool near_from = false, near_to = false;
    const Status from_status = cable_reference::ExpectedFixedStatus(ref_from.nu, ref_from.eta, &near_from);
    const Status to_status = cable_reference::ExpectedFixedStatus(ref_to.nu, ref_to.eta, &near_to);
    if (near_from || near_to) continue;
    if (from_status != Status::kOk || to_status != Status::kOk) {
      EXPECT_EQ(s, from_status != Status::kOk ? from_status : to_status);
      continue;
    }
    ASSERT_EQ(s, Status::kOk);
    ++checked;
    const double ref = double(ref_to.unstrained_length_m - ref_from.unstrained_length_m);
    change.Update(std::fabs(std::ldexp(got.change_q20, -kLengthBits) - ref),
                  LengthBound(double(ref_from.unstrained_length_m)) + LengthBound(double(ref_to.unstrained_length_m)),
                  p);
  }
  std::printf("[%s] fixed L0 change: max |error| %.3g m, max error/(sum of bounds) %.3f over %d pairs\n", cable.name,
              change.error, change.ratio_to_bound, checked);
  EXPECT_LE(change.ratio_to_bound, 1.0);
  EXPECT_GT(checked, 15000);
}

INSTANTIATE_TEST_SUITE_P(SteelCables, FixedAccuracy,
                         ::testing::Values(cable_reference::kCogiroCable, cable_reference::kCameraRobotCable,
                                           cable_reference::kHalfStiffCable),
                         [](const ::testing::TestParamInfo<SteelCable>& param_info) {
                           return std::string(param_info.param.name);
                         });

}  // namespace
}  // namespace cdpr::cable_fixed
