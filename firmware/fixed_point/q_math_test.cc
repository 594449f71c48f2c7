// fixed_point::Quotient and Sqrt against exact integer results (unsigned __int128 on the host), over random
// operands spread across every leading-zero count, and the sqrt seed table against long double.
#include "fixed_point/q_math.h"

#include <cmath>
#include <cstdint>
#include <random>

#include "gtest/gtest.h"

namespace cdpr::fixed_point {
namespace {

using U128 = unsigned __int128;

std::uint64_t RandomBits(std::mt19937_64& rng, int bits) {
  const std::uint64_t v = rng();
  return bits >= 64 ? v : (v >> (64 - bits)) | (std::uint64_t{1} << (bits - 1));
}

TEST(Quotient, WithinOneUnitPlusTwoToTheMinus29Relative) {
  std::mt19937_64 rng(41);
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t num = RandomBits(rng, 1 + int(rng() % 63));
    const std::uint64_t den = RandomBits(rng, 1 + int(rng() % 63));
    const int shift = int(rng() % 64);
    const U128 scaled = U128(num) << shift;
    const U128 exact_floor = scaled / den;
    const std::uint32_t got = Quotient(num, den, shift);
    if (exact_floor >= (U128(1) << 31) + 2) {
      ASSERT_GT(got, std::uint32_t{INT32_MAX}) << num << " / " << den << " << " << shift;
      continue;
    }
    if (exact_floor >= (U128(1) << 31) - 2) continue;  // either side of the limit
    const long double exact = (long double)num * std::ldexp(1.0L, shift) / (long double)den;
    const long double err = std::fabs((long double)got - exact);
    ASSERT_LE(err, 1.0L + exact * 0x1p-29L) << num << " / " << den << " << " << shift;
  }
}

// Below 2^20 the reciprocal's relative error (2^-29) moves the quotient by less than 2^-9: the result is the
// nearest integer wherever the exact quotient is not within 1e-3 of a tie (a truncation is off by one
// wherever its fraction is above one half).
TEST(Quotient, SmallQuotientsAreTheNearestInteger) {
  std::mt19937_64 rng(47);
  int checked = 0;
  for (int i = 0; i < 400000; ++i) {
    const std::uint64_t num = RandomBits(rng, 1 + int(rng() % 63));
    const std::uint64_t den = RandomBits(rng, 1 + int(rng() % 63));
    const int shift = int(rng() % 64);
    const U128 exact_floor = (U128(num) << shift) / den;
    if (exact_floor >= (U128(1) << 20)) continue;
    const long double exact = (long double)num * std::ldexp(1.0L, shift) / (long double)den;
    if (std::fabs(exact - std::floor(exact) - 0.5L) < 1e-3L) continue;
    ASSERT_EQ(Quotient(num, den, shift), std::uint32_t(std::lround(exact))) << num << " / " << den << " << " << shift;
    ++checked;
  }
  EXPECT_GT(checked, 100000);
  EXPECT_EQ(Quotient(3, 4, 0), 1u);  // 0.75: the last shift is the whole 64-bit product
  EXPECT_EQ(Quotient(1, 4, 0), 0u);  // 0.25
  EXPECT_EQ(Quotient(5, 8, 0), 1u);  // 0.625
}

// The normalized reciprocal 2^63 / d for d in [2^31, 2^32): from below, relative error below 2^-31, i.e. within
// two units of the exact value (the second-order Newton step; the first order alone is off by up to ten).
TEST(Quotient, ReciprocalHasThirtyOneCorrectBits) {
  std::mt19937_64 rng(59);
  long double worst = 0.0L;
  for (int i = 0; i < 1000000; ++i) {
    const std::uint32_t d = i < 2 ? (i == 0 ? 0x80000000u : 0xFFFFFFFFu) : std::uint32_t(rng() | 0x80000000u);
    const long double exact = std::ldexp(1.0L, 63) / (long double)d;
    const long double r = internal::NormalizedReciprocal(d);
    ASSERT_LE(r, exact) << d;
    worst = std::fmax(worst, exact - r);
  }
  EXPECT_LT(worst, 2.0L);
}

TEST(Quotient, EdgeCases) {
  EXPECT_EQ(Quotient(0, 12345, 10), 0u);
  EXPECT_EQ(Quotient(1, 1, 0), 1u);
  EXPECT_EQ(Quotient(6, 3, 0), 2u);
  EXPECT_EQ(Quotient(1, 3, 1), 1u);  // 0.667 rounds to 1
  EXPECT_EQ(Quotient(1, 5, 1), 0u);  // 0.4 rounds to 0
  EXPECT_NEAR(double(Quotient(1, 1, 30)), 0x1p30, 1.0);
  EXPECT_NEAR(double(Quotient(3, 2, 30)), 0x1.8p30, 1.0);
  EXPECT_GT(Quotient(1, 1, 31), std::uint32_t{INT32_MAX});  // 2^31 is refused
  EXPECT_EQ(Quotient(1, 1, 61), UINT32_MAX);
  EXPECT_EQ(Quotient(1, std::uint64_t{1} << 40, 0), 0u);
  EXPECT_NEAR(double(Quotient(UINT64_MAX, UINT64_MAX, 30)), 0x1p30, 1.0);
}

TEST(Sqrt, WithinOneOfTheExactRoot) {
  std::mt19937_64 rng(43);
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t x = RandomBits(rng, 1 + int(rng() % 62));
    const std::uint32_t got = Sqrt(x);
    const long double exact = std::sqrt((long double)x);
    ASSERT_LE(std::fabs((long double)got - exact), 1.0L) << x;
  }
  EXPECT_EQ(Sqrt(1), 1u);
  EXPECT_EQ(Sqrt(4), 2u);
  EXPECT_EQ(Sqrt(std::uint64_t{1} << 46), 1u << 23);
  EXPECT_NEAR(double(Sqrt(std::uint64_t{1} << 62)), 0x1p31, 1.0);
  EXPECT_LE(std::fabs((long double)Sqrt((std::uint64_t{1} << 62) - 1) -
                      std::sqrt((long double)((std::uint64_t{1} << 62) - 1))),
            1.0L);
}

// The last shift rounds: on this seeded sample (as on 4 million operands tried) the error stays within 0.75
// (0.5 from that rounding, the rest from the residual correction); a truncating last shift reaches 1.
TEST(Sqrt, LastShiftRoundsToWithinThreeQuarters) {
  std::mt19937_64 rng(53);
  long double worst = 0.0L;
  for (int i = 0; i < 400000; ++i) {
    const std::uint64_t x = RandomBits(rng, 1 + int(rng() % 62));
    worst = std::fmax(worst, std::fabs((long double)Sqrt(x) - std::sqrt((long double)x)));
  }
  EXPECT_LE(worst, 0.75L);
  EXPECT_GT(worst, 0.7L);  // the sample reaches the bound's neighbourhood
}

TEST(Sqrt, SeedTableIsInverseSqrtAtIntervalMidpoints) {
  for (int i = 0; i < 48; ++i) {
    const long double mid = (i + 16 + 0.5L) / 64.0L;
    EXPECT_EQ(internal::kInverseSqrtSeed[i], std::lround(16384.0L / std::sqrt(mid))) << i;
  }
}

TEST(RoundShift, RoundsToNearestTiesUp) {
  EXPECT_EQ(RoundShift(3, 1), 2);    // 1.5 -> 2
  EXPECT_EQ(RoundShift(-3, 1), -1);  // -1.5 -> -1
  EXPECT_EQ(RoundShift(5, 2), 1);    // 1.25 -> 1
  EXPECT_EQ(RoundShift(7, 2), 2);    // 1.75 -> 2
}

TEST(MulShift, TruncatesTowardsMinusInfinity) {
  EXPECT_EQ(MulShift(3, 1, 1), 1);                               // 1.5 -> 1
  EXPECT_EQ(MulShift(-3, 1, 1), -2);                             // -1.5 -> -2
  EXPECT_EQ(MulShift(7, 1, 2), 1);                               // 1.75 -> 1
  EXPECT_EQ(MulShift(INT32_MAX, INT32_MAX, 31), INT32_MAX - 1);  // (2^31-1)^2 / 2^31 = 2^31 - 2 + 2^-31
  EXPECT_EQ(MulShift(INT32_MIN, INT32_MIN, 32), std::int64_t{1} << 30);
  EXPECT_TRUE(FitsInt32(INT32_MAX));
  EXPECT_TRUE(FitsInt32(INT32_MIN));
  EXPECT_FALSE(FitsInt32(std::int64_t{INT32_MAX} + 1));
  EXPECT_FALSE(FitsInt32(std::int64_t{INT32_MIN} - 1));
}

}  // namespace
}  // namespace cdpr::fixed_point
