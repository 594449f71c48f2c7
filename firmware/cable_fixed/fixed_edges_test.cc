// The fixed-point model's limits where its integer quotients round, and the terms its envelope sweep cannot
// see: each validity limit at the exact input where the quotient that would catch it instead rounds to just
// inside (so only the exact integer test before it refuses the input), the midspan-slope limit on both sides
// of its exact edge, the end slopes' last rounding, and the third-order term on a stretchy cable, where it is
// large enough to be checked against the literal (31) in __float128.
#include <cmath>
#include <cstdint>

#include "cable_fixed/fixed_catenary.h"
#include "cable_reference/fixed_inputs.h"
#include "cable_reference/float128_math.h"
#include "cable_reference/literal_catenary.h"
#include "gtest/gtest.h"

namespace cdpr::cable_fixed {
namespace {

using cable_reference::FromQ;
using cable_reference::Quad;
using cable_reference::ToQ;

cable::literal::LiteralEvaluation<Quad> Reference(std::int32_t tbx_q16, const PlaneEndpoint& end,
                                                  const CableProperties& c, SeriesOrder order) {
  return cable::literal::Evaluate<Quad>(FromQ(tbx_q16, kForceBits), FromQ(end.span_q20, kLengthBits),
                                        FromQ(end.height_q20, kLengthBits), FromQ(c.weight_per_length_q24, kWeightBits),
                                        Quad(c.axial_stiffness_n), order);
}

// nu = w xb / tbx = 4 exactly with tbx = 9 units of Q16: (w xb) / tbx in Q28 is 2^30 exactly. Only the exact
// test w xb >= tbx 2^30 decides; the quotient, within one unit, could land on either side of it.
TEST(FixedLimits, TooSlackAtExactlyNuFourByTheExactTest) {
  const CableProperties cable{9 << 8, 1'000'000};  // w = 9 * 2^-16 N/m
  const PlaneEndpoint end{4 << 20, 0};             // xb = 4 m: w xb = 9 * 2^30 * 2^-44
  std::int32_t nu = -1;
  EXPECT_EQ(ValidateFixedShapeInputs(9, end, cable, &nu), Status::kTooSlack);
  EXPECT_EQ(nu, -1);
  CableEvaluation e{};
  EXPECT_EQ(Evaluate(9, end, cable, SeriesOrder::kThirdOrder, &e), Status::kTooSlack);
  ASSERT_EQ(ValidateFixedShapeInputs(10, end, cable, &nu), Status::kOk);  // one force step more: nu = 3.6
  EXPECT_NEAR(std::ldexp(double(nu), -kNuBits), 3.6, 0x1p-27);
}

// tbx = EA0 = 9 N: the strain is 1 exactly, which the quotient tbx 2^15 / EA0 in Q31 returns as 2^31 - 1.
// Only the exact test tbx >= EA0 refuses it before the strain products could overflow.
TEST(FixedLimits, StrainOfExactlyOneWhereTheQuotientRoundsBelowIt) {
  const CableProperties cable{1, 9};
  const PlaneEndpoint end{1 << 20, 0};
  ASSERT_EQ(fixed_point::Quotient(std::uint64_t{9} << 16, 9, 15), std::uint32_t{INT32_MAX});
  CableEvaluation e{};
  EXPECT_EQ(Evaluate(9 << 16, end, cable, SeriesOrder::kMassOnly, &e), Status::kStrainTooLarge);
  EXPECT_EQ(Evaluate((9 << 16) - 1, end, cable, SeriesOrder::kMassOnly, &e), Status::kStrainTooLarge);
}

// eta <= 1/8 is evaluated, above it refused. On a nearly weightless level cable (w = 2^-24 N/m: C = 1 and
// q = 1 exactly in Q26 and Q23) eta is the strain tbx / EA0: 9 N on EA0 = 72 N is 1/8 exactly (2^28 in Q31,
// kept), one unit of Q16 more is refused, at every order.
TEST(FixedLimits, StrainLimitAtExactlyOneEighth) {
  const CableProperties cable{1, 72};
  const PlaneEndpoint end{1 << 20, 0};
  for (int order = 1; order <= 3; ++order) {
    CableEvaluation e{};
    ASSERT_EQ(Evaluate(9 << 16, end, cable, static_cast<SeriesOrder>(order), &e), Status::kOk) << order;
    EXPECT_EQ(e.eta_q31, std::int32_t{1} << 28);
    EXPECT_EQ(Evaluate((9 << 16) + 1, end, cable, static_cast<SeriesOrder>(order), &e), Status::kStrainTooLarge)
        << order;
  }
}

// |k| <= kMaxMidspanSlopeQ23 is evaluated, one unit more is kOverflow. A weightless cable (sigma = 1 exactly)
// at xb near 7 m makes k = zb 2^23 / xb (both in Q20), which steps by more than one unit of Q23 per unit of
// zb: the span and height where k lands exactly on the limit are searched with fixed_point::Quotient, the
// model's own division (fixed_point_test checks it against __int128).
TEST(FixedLimits, MidspanSlopeLimitAtItsExactEdge) {
  const CableProperties cable{1, 2'000'000'000};
  const auto slope_of = [](std::int32_t span, std::int32_t zb) {
    return fixed_point::Quotient(std::uint32_t(zb), std::uint64_t(std::uint32_t(span)) << 28, 51);
  };
  const auto limit = static_cast<std::uint32_t>(internal::kMaxMidspanSlopeQ23);
  std::int32_t span = 0, at_limit = 0;
  for (std::int32_t xb = 7 << 20; xb < (7 << 20) + 4096 && at_limit == 0; ++xb) {
    const auto zb = static_cast<std::int32_t>(std::int64_t{limit} * xb >> 23);
    for (std::int32_t z = zb - 1; z <= zb + 1; ++z) {
      if (slope_of(xb, z) == limit) span = xb, at_limit = z;
    }
  }
  ASSERT_NE(at_limit, 0) << "no span and height with k exactly at the limit";
  ASSERT_GT(slope_of(span, at_limit + 1), limit);
  CableEvaluation e{};
  const std::int32_t tbx = 30000 << 16;
  for (const int sign : {1, -1}) {
    EXPECT_EQ(Evaluate(tbx, PlaneEndpoint{span, sign * at_limit}, cable, SeriesOrder::kThirdOrder, &e), Status::kOk)
        << sign;
    EXPECT_NEAR(std::ldexp(double(e.tan_beta_b_q22), -kSlopeBits), sign * std::ldexp(double(limit), -23), 1e-5);
    EXPECT_EQ(Evaluate(tbx, PlaneEndpoint{span, sign * (at_limit + 1)}, cable, SeriesOrder::kThirdOrder, &e),
              Status::kOverflow)
        << sign;
  }
}

// tan(beta_a) in (-512, 512), checked apart from tan(beta_b): B far below A makes only tan(beta_a) too steep.
// h = 1 (nu = 2): C = 1.543, S = 1.175, sigma = 1.175; zb = -480 m at xb = 2 m: k = -204,
// tan_b = kC + qS = -75 (in range), tan_a = kC - qS = -555 (not).
TEST(FixedLimits, SlopeAtAOutOfRangeWhileTheSlopeAtBIsNot) {
  const CableProperties cable{1 << 24, 2'000'000'000};
  CableEvaluation e{};
  EXPECT_EQ(Evaluate(1 << 16, PlaneEndpoint{2 << 20, ToQ(-480.0, kLengthBits)}, cable, SeriesOrder::kThirdOrder, &e),
            Status::kOverflow);
  ASSERT_EQ(Evaluate(1 << 16, PlaneEndpoint{2 << 20, ToQ(-320.0, kLengthBits)}, cable, SeriesOrder::kThirdOrder, &e),
            Status::kOk);
  EXPECT_NEAR(std::ldexp(double(e.tan_beta_a_q22), -kSlopeBits), -370.0, 1.0);
}

// On a level cable (zb = 0, so k = 0 and q = 1 exactly) tan(beta_b) = sinh(h) and tan(beta_a) = -sinh(h) come
// from S in Q26 by one rounding to Q22. S is within 2 units of Q26 of sinh(h) below h = 1/2 (no doublings), so
// both slopes are within 0.5 + 2/16 units of Q22 of the exact value: a truncation instead (up to one unit)
// is seen at the forces where the exact slope's fraction is above 0.625.
TEST(FixedRounding, LevelCableSlopesAreRoundedToNearest) {
  const CableProperties cable{ToQ(0.62784, kWeightBits), 287179};
  double worst_b = 0.0, worst_a = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const PlaneEndpoint end{ToQ(30.0, kLengthBits), 0};
    const std::int32_t tbx = ToQ(20.0 + 0.37 * i, kForceBits);  // nu from 0.94 down to 0.012
    CableEvaluation e{};
    ASSERT_EQ(Evaluate(tbx, end, cable, SeriesOrder::kMassOnly, &e), Status::kOk) << i;
    const auto ref = Reference(tbx, end, cable, SeriesOrder::kMassOnly);
    worst_b = std::fmax(worst_b, std::fabs(double(e.tan_beta_b_q22) - std::ldexp(double(ref.tan_beta_b), kSlopeBits)));
    worst_a = std::fmax(worst_a, std::fabs(double(e.tan_beta_a_q22) - std::ldexp(double(ref.tan_beta_a), kSlopeBits)));
  }
  std::printf("level cable: worst slope error %.3f (B), %.3f (A) units of Q22\n", worst_b, worst_a);
  EXPECT_LE(worst_b, 0.625);
  EXPECT_LE(worst_a, 0.625);
}

// The third-order term of (31), s^2 first ((s q)^2 + (4/3)(s q S)^2 - (s S)^2), is below the envelope's
// length bound on steel cables (eta nu < 1e-3). On a stretchy rope (nu up to 0.4)
// it is centimetres, and its every coefficient shows: L0 within 10 um + 1e-6 L0 of the literal (31), up to the
// model's strain limit eta <= 1/8 (EA0 = 6 kN: 5 of the 45 points are beyond it, and refused).
TEST(FixedThirdOrder, StretchyRopeMatchesTheLiteralSeries) {
  const CableProperties rope{ToQ(2.0, kWeightBits), 6000};
  int checked = 0;
  double largest_term = 0.0;
  for (const double xb : {5.0, 12.0, 25.0}) {
    for (const double zb : {-10.0, -2.0, 0.0, 3.0, 12.0}) {
      for (const double tbx_n : {150.0, 300.0, 600.0}) {
        const std::int32_t tbx = ToQ(tbx_n, kForceBits);
        const PlaneEndpoint end{ToQ(xb, kLengthBits), ToQ(zb, kLengthBits)};
        CableEvaluation e{};
        const Status s = Evaluate(tbx, end, rope, SeriesOrder::kThirdOrder, &e);
        const auto third = Reference(tbx, end, rope, SeriesOrder::kThirdOrder);
        bool near_edge = false;
        const Status expected = cable_reference::ExpectedFixedStatus(third.nu, third.eta, &near_edge);
        if (near_edge) continue;
        ASSERT_EQ(s, expected) << xb << " " << zb << " " << tbx_n;
        if (s != Status::kOk) continue;
        const double l0 = double(third.unstrained_length_m);
        const double second = double(Reference(tbx, end, rope, SeriesOrder::kMassAndElastic).unstrained_length_m);
        largest_term = std::fmax(largest_term, std::fabs(l0 - second));
        EXPECT_NEAR(std::ldexp(double(e.unstrained_length_q20), -kLengthBits), l0, 10e-6 + 1e-6 * l0)
            << xb << " " << zb << " " << tbx_n;
        ++checked;
      }
    }
  }
  std::printf("stretchy rope: %d points, largest third-order term %.4f m\n", checked, largest_term);
  EXPECT_GE(checked, 30);
  EXPECT_GT(largest_term, 0.01);
}

}  // namespace
}  // namespace cdpr::cable_fixed
