// Properties of the fixed-point cable model: every bad input gets its status (in the float model's order),
// each representable-range limit is tested on both sides of its edge, outputs are monotonic in tbx where the
// exact model is, and the model agrees with the float model's statuses on valid input.
#include "cable_fixed/fixed_catenary.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>

#include "cable/length_sensitivity.h"
#include "cable_reference/envelope.h"
#include "cable_reference/fixed_inputs.h"
#include "cable_reference/float128_math.h"
#include "cable_reference/literal_catenary.h"
#include "gtest/gtest.h"

namespace cdpr::cable_fixed {
namespace {

using cable_reference::FromQ;
using cable_reference::Quad;
using cable_reference::ToQ;

const CableProperties kCogiro = cable_reference::ToFixed(cable_reference::kCogiroCable);

Status Eval(double tbx_n, double xb_m, double zb_m, const CableProperties& cable = kCogiro,
            SeriesOrder order = SeriesOrder::kThirdOrder, CableEvaluation* out = nullptr) {
  CableEvaluation e{};
  const Status s =
      Evaluate(ToQ(tbx_n, kForceBits), PlaneEndpoint{ToQ(xb_m, kLengthBits), ToQ(zb_m, kLengthBits)}, cable, order, &e);
  if (out != nullptr) *out = e;
  return s;
}

TEST(FixedStatus, EveryBadInputGetsItsStatus) {
  CableEvaluation e{};
  const PlaneEndpoint good{ToQ(7.0, kLengthBits), ToQ(-4.0, kLengthBits)};
  const std::int32_t tbx = ToQ(800.0, kForceBits);
  EXPECT_EQ(Evaluate(tbx, good, kCogiro, SeriesOrder::kThirdOrder, nullptr), Status::kNullOutput);
  EXPECT_EQ(Evaluate(tbx, good, kCogiro, static_cast<SeriesOrder>(0), &e), Status::kInvalidOrder);
  EXPECT_EQ(Evaluate(tbx, good, kCogiro, static_cast<SeriesOrder>(4), &e), Status::kInvalidOrder);
  for (std::int32_t span : {0, -1, INT32_MIN}) {
    EXPECT_EQ(Evaluate(tbx, PlaneEndpoint{span, good.height_q20}, kCogiro, SeriesOrder::kThirdOrder, &e),
              Status::kSpanNotPositive);
  }
  for (std::int32_t force : {0, -1, INT32_MIN}) {
    EXPECT_EQ(Evaluate(force, good, kCogiro, SeriesOrder::kThirdOrder, &e), Status::kHorizontalForceNotPositive);
  }
  for (std::int32_t w : {0, -1, INT32_MIN}) {
    EXPECT_EQ(Evaluate(tbx, good, CableProperties{w, kCogiro.axial_stiffness_n}, SeriesOrder::kThirdOrder, &e),
              Status::kWeightNotPositive);
  }
  for (std::int32_t ea : {0, -1, INT32_MIN}) {
    EXPECT_EQ(Evaluate(tbx, good, CableProperties{kCogiro.weight_per_length_q24, ea}, SeriesOrder::kThirdOrder, &e),
              Status::kStiffnessNotPositive);
  }
  // The float model's order: span, then force, then weight, then stiffness.
  EXPECT_EQ(Evaluate(0, PlaneEndpoint{0, 0}, CableProperties{0, 0}, SeriesOrder::kThirdOrder, &e),
            Status::kSpanNotPositive);
  EXPECT_EQ(Evaluate(0, good, CableProperties{0, 0}, SeriesOrder::kThirdOrder, &e),
            Status::kHorizontalForceNotPositive);
  EXPECT_EQ(Evaluate(tbx, good, CableProperties{0, 0}, SeriesOrder::kThirdOrder, &e), Status::kWeightNotPositive);
}

TEST(FixedStatus, OutputUntouchedUnlessOk) {
  CableEvaluation e{1, 2, 3, 4, 5};
  EXPECT_EQ(Evaluate(0, PlaneEndpoint{1 << 20, 0}, kCogiro, SeriesOrder::kThirdOrder, &e),
            Status::kHorizontalForceNotPositive);
  EXPECT_EQ(e.unstrained_length_q20, 1);
  EXPECT_EQ(e.eta_q31, 5);
  LengthChange c{7};
  EXPECT_EQ(
      UnstrainedLengthChange(ToQ(800, kForceBits), 0, PlaneEndpoint{1 << 20, 0}, kCogiro, SeriesOrder::kThirdOrder, &c),
      Status::kHorizontalForceNotPositive);
  EXPECT_EQ(c.change_q20, 7);
  EXPECT_EQ(UnstrainedLengthChange(ToQ(800, kForceBits), ToQ(900, kForceBits), PlaneEndpoint{1 << 20, 0}, kCogiro,
                                   SeriesOrder::kThirdOrder, nullptr),
            Status::kNullOutput);
}

// nu = w xb / tbx < 4: exactly 4 is refused, one force step above it is not.
TEST(FixedStatus, TooSlackAtNuFour) {
  const CableProperties cable{1 << 24, 1'000'000};  // w = 1 N/m exactly
  const PlaneEndpoint end{8 << 20, 0};              // xb = 8 m
  CableEvaluation e{};
  EXPECT_EQ(Evaluate(2 << 16, end, cable, SeriesOrder::kThirdOrder, &e), Status::kTooSlack);  // nu = 4
  EXPECT_EQ(Evaluate(1 << 16, end, cable, SeriesOrder::kThirdOrder, &e), Status::kTooSlack);
  ASSERT_EQ(Evaluate((2 << 16) + 1, end, cable, SeriesOrder::kThirdOrder, &e), Status::kOk);
  EXPECT_NEAR(std::ldexp(e.nu_q28, -kNuBits), 4.0 / (1.0 + 0x1p-17), 0x1p-27);
}

// |k| = |zb| / (xb sigma) < 256: at xb = 1 m and a stiff cable (sigma = 1 + 3e-14), zb = 255.99 m is evaluated
// and 256 m refused.
TEST(FixedStatus, MidspanSlopeLimitAt256) {
  const CableProperties light{1, 2'000'000'000};
  CableEvaluation e{};
  EXPECT_EQ(Eval(30000.0, 1.0, 255.99, light, SeriesOrder::kThirdOrder, &e), Status::kOk);
  EXPECT_NEAR(std::ldexp(e.tan_beta_b_q22, -kSlopeBits), 255.99, 1e-5);
  EXPECT_EQ(Eval(30000.0, 1.0, 256.0, light), Status::kOverflow);
  EXPECT_EQ(Eval(30000.0, 1.0, -256.0, light), Status::kOverflow);
  EXPECT_EQ(Eval(30000.0, 1.0, -255.99, light), Status::kOk);
}

// tan(beta) in (-512, 512): a slack, steep cable whose k is representable but whose end slope is not.
TEST(FixedStatus, SlopeLimitAt512) {
  const CableProperties cable{1 << 24, 2'000'000'000};
  CableEvaluation e{};
  // h = 1 (nu = 2): C = 1.543, S = 1.175, sigma = 1.175; k = 240 / 1.175 = 204: tan_b = kC + qS = 555.
  EXPECT_EQ(Eval(1.0, 2.0, 480.0, cable), Status::kOverflow);
  // k = 160 / 1.175 = 136: tan_b = 370, within range.
  EXPECT_EQ(Eval(1.0, 2.0, 320.0, cable, SeriesOrder::kThirdOrder, &e), Status::kOk);
}

// L0 < 2048 m: a chord of 2000 * sqrt(2) m is refused, one of 1400 * sqrt(2) m = 1980 m is not.
TEST(FixedStatus, LengthLimitAt2048Metres) {
  const CableProperties cable{1 << 10, 2'000'000'000};
  EXPECT_EQ(Eval(30000.0, 2000.0, 2000.0, cable), Status::kOverflow);
  CableEvaluation e{};
  ASSERT_EQ(Eval(30000.0, 1400.0, 1400.0, cable, SeriesOrder::kThirdOrder, &e), Status::kOk);
  EXPECT_NEAR(std::ldexp(e.unstrained_length_q20, -kLengthBits), 1400.0 * std::sqrt(2.0), 0.5);
}

// eta = max tension / EA0 above 1/8 is kStrainTooLarge, at every order, on both sides of the edge: EA0 (whole
// newtons) is 8 times the exact maximum tension of the cable rounded up (eta just below 1/8, by 7e-7, several
// times the computed eta's error bound) and down (just above).
TEST(FixedStatus, StrainTooLargeAboveEtaOneEighth) {
  const double tbx = 20000.0, xb = 6.0, zb = -3.0;
  const cable_reference::FixedPoint f =
      cable_reference::ToFixed(cable_reference::EnvelopePoint{float(tbx), float(xb), float(zb)});
  const auto shape = cable::literal::Evaluate<Quad>(
      FromQ(f.horizontal_force_q16, kForceBits), FromQ(f.end.span_q20, kLengthBits),
      FromQ(f.end.height_q20, kLengthBits), FromQ(kCogiro.weight_per_length_q24, kWeightBits), Quad(1),
      SeriesOrder::kMassOnly);
  const double max_tension = double(shape.eta);  // with EA0 = 1, eta is the maximum tension in N
  for (int order = 1; order <= 3; ++order) {
    CableEvaluation e{};
    const auto below = static_cast<std::int32_t>(std::ceil(8 * max_tension));
    const auto above = static_cast<std::int32_t>(std::floor(8 * max_tension));
    EXPECT_EQ(Evaluate(f.horizontal_force_q16, f.end, CableProperties{kCogiro.weight_per_length_q24, below},
                       static_cast<SeriesOrder>(order), &e),
              Status::kOk);
    EXPECT_NEAR(std::ldexp(e.eta_q31, -kEtaBits), max_tension / below, 1.25e-7);  // EtaBound at 1/8
    EXPECT_GT(max_tension / below, 0.125 - 1.0 / (64 * max_tension));
    EXPECT_EQ(Evaluate(f.horizontal_force_q16, f.end, CableProperties{kCogiro.weight_per_length_q24, above},
                       static_cast<SeriesOrder>(order), &e),
              Status::kStrainTooLarge);
  }
  // tbx >= EA0: the strain alone reaches 1.
  EXPECT_EQ(Eval(2000.0, 6.0, -3.0, CableProperties{kCogiro.weight_per_length_q24, 2000}), Status::kStrainTooLarge);
}

// Over the envelope the status is kOk exactly where the exact nu is below 4 and eta at most 1/8, kTooSlack and
// kStrainTooLarge beyond (the limits of the header comment), for the three test cables.
TEST(FixedStatus, ValidityLimitsOverTheEnvelope) {
  cable_reference::EnvelopeSampler sampler(99);
  int refused[2] = {0, 0};
  for (const cable_reference::SteelCable& c :
       {cable_reference::kCogiroCable, cable_reference::kCameraRobotCable, cable_reference::kHalfStiffCable}) {
    const CableProperties props = cable_reference::ToFixed(c);
    for (int i = 0; i < 20000; ++i) {
      const cable_reference::FixedPoint f = cable_reference::ToFixed(sampler.Next());
      CableEvaluation e{};
      const Status s = Evaluate(f.horizontal_force_q16, f.end, props, SeriesOrder::kMassOnly, &e);
      const auto ref = cable::literal::Evaluate<Quad>(
          FromQ(f.horizontal_force_q16, kForceBits), FromQ(f.end.span_q20, kLengthBits),
          FromQ(f.end.height_q20, kLengthBits), FromQ(props.weight_per_length_q24, kWeightBits),
          Quad(props.axial_stiffness_n), SeriesOrder::kMassOnly);
      bool near_edge = false;
      const Status expected = cable_reference::ExpectedFixedStatus(ref.nu, ref.eta, &near_edge);
      if (near_edge) continue;
      ASSERT_EQ(s, expected) << i << " " << c.name;
      refused[0] += s == Status::kTooSlack;
      refused[1] += s == Status::kStrainTooLarge;
    }
  }
  // The sweep reaches both limits (the camera robot's slack cables, the steep stretched ones).
  EXPECT_GT(refused[0], 10);
  EXPECT_GT(refused[1], 100);
}

// As tbx grows at fixed B, the exact tan(beta_b) falls and tan(beta_a) rises; the exact L0 falls except where
// the order-3 series itself turns (eta above about 1/2, see the sign of dL0/dtbx from length_sensitivity.h in
// long double, an independent code path). Between neighbouring force values (1/65536 N apart) the exact
// change is far below one output step, and the roundings of the intermediates can step back: the promise
// is that no output steps back by more than 8 units for L0 (7.6 um, below the 10 um floor of its bound) and
// 16 units for the slopes (3.8e-6, below the 1e-5 floor), over neighbouring forces and over 0.37 N steps.
TEST(FixedMonotonic, InHorizontalForce) {
  constexpr std::int32_t kMaxReversal[3] = {8, 16, 16};  // L0, tan_b, -tan_a
  cable_reference::EnvelopeSampler sampler(314);
  std::int32_t worst_fine[3] = {0, 0, 0};
  std::int32_t worst_coarse[3] = {0, 0, 0};
  int runs = 0, l0_steps_skipped = 0;
  for (const cable_reference::SteelCable& c : {cable_reference::kCogiroCable, cable_reference::kCameraRobotCable}) {
    const CableProperties props = cable_reference::ToFixed(c);
    const cable::CableProperties<long double> exact_props{(long double)FromQ(props.weight_per_length_q24, kWeightBits),
                                                          (long double)props.axial_stiffness_n};
    for (int i = 0; i < 300; ++i) {
      const cable_reference::FixedPoint f = cable_reference::ToFixed(sampler.Next());
      const cable::PlaneEndpoint<long double> exact_end{(long double)FromQ(f.end.span_q20, kLengthBits),
                                                        (long double)FromQ(f.end.height_q20, kLengthBits)};
      for (int order = 1; order <= 3; ++order) {
        auto exact_l0_falls = [&](std::int32_t force) {
          cable::LengthSensitivity<long double> d{};
          return cable::EvaluateLengthSensitivity<long double>(FromQ(force, kForceBits), exact_end, exact_props,
                                                               static_cast<SeriesOrder>(order), &d) == Status::kOk &&
                 d.length_per_force_m_per_n < 0;
        };
        CableEvaluation previous{};
        bool have_previous = false;
        bool previous_falls = false;
        // 400 neighbouring raw forces, then 400 steps of 0.37 N.
        std::int32_t force = f.horizontal_force_q16;
        for (int step = 0; step < 800; ++step) {
          const bool fine = step < 400;
          if (step == 400) have_previous = false;
          force += fine ? 1 : 24248;
          if (force > ToQ(20000.0, kForceBits)) break;
          CableEvaluation e{};
          if (Evaluate(force, f.end, props, static_cast<SeriesOrder>(order), &e) != Status::kOk) {
            have_previous = false;
            continue;
          }
          const bool falls = exact_l0_falls(force);
          if (have_previous) {
            const std::int32_t back[3] = {e.unstrained_length_q20 - previous.unstrained_length_q20,
                                          e.tan_beta_b_q22 - previous.tan_beta_b_q22,
                                          previous.tan_beta_a_q22 - e.tan_beta_a_q22};
            for (int k = 0; k < 3; ++k) {
              if (k == 0 && !(falls && previous_falls)) {
                ++l0_steps_skipped;
                continue;
              }
              std::int32_t& worst = (fine ? worst_fine : worst_coarse)[k];
              worst = std::max(worst, back[k]);
            }
          }
          previous = e;
          previous_falls = falls;
          have_previous = true;
        }
        ++runs;
      }
    }
  }
  std::printf(
      "largest step back, neighbouring forces: L0 %d, tan_b %d, tan_a %d output units; 0.37 N steps: %d, %d, %d"
      " (%d L0 steps where the exact L0 rises left out)\n",
      worst_fine[0], worst_fine[1], worst_fine[2], worst_coarse[0], worst_coarse[1], worst_coarse[2], l0_steps_skipped);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(worst_fine[k], kMaxReversal[k]) << k;
    EXPECT_LE(worst_coarse[k], kMaxReversal[k]) << k;
  }
  EXPECT_EQ(runs, 1800);
}

}  // namespace
}  // namespace cdpr::cable_fixed
