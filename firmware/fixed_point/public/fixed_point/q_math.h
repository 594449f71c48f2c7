// Integer arithmetic for the fixed-point cable model (firmware/cable_fixed): int32 values in binary Q formats
// (value = raw / 2^F), int64 intermediates, no float, no libm, no 64-bit division (a library call on the
// Cortex-M3/M0). docs/cable_model_numerics.md, section 8, gives each routine's error.
#pragma once

#include <cstdint>

namespace cdpr::fixed_point {

// Arithmetic shift right by `shift` (1..62) with rounding to nearest, ties up. `value` must leave headroom
// for the added half (|value| < 2^62), which every caller's Q formats guarantee.
constexpr std::int64_t RoundShift(std::int64_t value, int shift) {
  return (value + (std::int64_t{1} << (shift - 1))) >> shift;
}

// floor(a * b / 2^shift) as int64 (the caller checks the range it needs). Truncation, not rounding: on the
// Cortex-M3 the rounding add costs two instructions per product, and the bias of at most one unit of the
// result's format is part of each error budget (docs/cable_model_numerics.md, section 8).
inline std::int64_t MulShift(std::int32_t a, std::int32_t b, int shift) {
#if defined(__arm__)
  // One smull. Written out because GCC turns a 64-bit product by a known constant into shifts and adds
  // (three times longer on the M3) and, after a range check on an int64, forgets that both factors are
  // 32-bit and multiplies in 64 bits (three multiplies).
  std::int64_t product;
  asm("smull %Q0, %R0, %1, %2" : "=&r"(product) : "r"(a), "r"(b));
  return product >> shift;
#else
  return (static_cast<std::int64_t>(a) * b) >> shift;
#endif
}

// True when `value` fits an int32: every narrowing of an intermediate goes through this test, so an input
// outside the representable range becomes a status, never a wrapped number.
constexpr bool FitsInt32(std::int64_t value) { return value >= INT32_MIN && value <= INT32_MAX; }

constexpr int LeadingZeros64(std::uint64_t x) {
  const auto hi = static_cast<std::uint32_t>(x >> 32);
  return hi != 0 ? __builtin_clz(hi) : 32 + __builtin_clz(static_cast<std::uint32_t>(x));
}

namespace internal {

// The leading 32 bits of x > 0 (bit 31 set) and the count of zeros above them, without a 64-bit variable
// shift when x fits 32 bits (most operands here do).
constexpr std::uint32_t LeadingBits(std::uint64_t x, int* zeros) {
  const auto hi = static_cast<std::uint32_t>(x >> 32);
  const auto lo = static_cast<std::uint32_t>(x);
  if (hi == 0) {
    const int z = __builtin_clz(lo);
    *zeros = 32 + z;
    return lo << z;
  }
  const int z = __builtin_clz(hi);
  *zeros = z;
  return (hi << z) | ((lo >> 1) >> (31 - z));
}

// 2^63 / d for d in [2^31, 2^32), from below, relative error < 2^-31: a 32-bit udiv gives r0 = (2^63 / d)
// (1 - e) with e < 2^-14.4, and r0 (1 + e + e^2) = (2^63 / d)(1 - e^3) is the second-order Newton step.
// d r0 <= 2^63, so e never wraps; every intermediate fits its type.
constexpr std::uint32_t NormalizedReciprocal(std::uint32_t d) {
  const std::uint32_t r0 = (0xFFFF'FFFFu / ((d >> 15) + 1u)) << 16;
  const auto e = static_cast<std::uint32_t>(((std::uint64_t{1} << 63) - std::uint64_t{d} * r0) >> 17);  // e 2^46
  const auto first = static_cast<std::uint32_t>((std::uint64_t{r0} * e) >> 46);                         // r0 e
  const auto second = static_cast<std::uint32_t>((std::uint64_t{first} * e) >> 46);                     // r0 e^2
  return r0 + first + second;
}

}  // namespace internal

// num * 2^shift / den for den > 0, shift in [0, 63], rounded to nearest within 1 + 2^-29 of the quotient
// (both operands are cut to their leading 32 bits and the reciprocal has 31 correct bits), for quotients
// below 2^31 - 2 (0 for num = 0). A quotient of 2^31 + 2 or more returns a value above INT32_MAX (saturated
// at UINT32_MAX), which every caller refuses: only int32 results are ever needed, so the last shift is a
// 32-bit one.
constexpr std::uint32_t Quotient(std::uint64_t num, std::uint64_t den, int shift) {
  if (num == 0) return 0;
  int num_zeros = 0, den_zeros = 0;
  const std::uint32_t num_top = internal::LeadingBits(num, &num_zeros);
  const std::uint32_t den_top = internal::LeadingBits(den, &den_zeros);
  // num / den = num_top r 2^(den_zeros - num_zeros - 63), r = 2^63 / den_top; the product is in [2^62, 2^64).
  const std::uint64_t product = std::uint64_t{num_top} * internal::NormalizedReciprocal(den_top);
  const int right = 63 + num_zeros - den_zeros - shift;
  if (right < 32) return UINT32_MAX;
  const auto high = static_cast<std::uint32_t>(product >> 32);
  if (right == 32) return high == UINT32_MAX ? high : high + (static_cast<std::uint32_t>(product) >> 31);
  if (right > 64) return 0;
  return ((high >> (right - 33)) + 1) >> 1;
}

namespace internal {

// 1/sqrt(a) in Q14 at the middle of each of the 48 intervals a in [16/64, 64/64) (index: the top 6 bits of a);
// fixed_point_test recomputes it. Relative error of a seed: below 1.6 %.
constexpr std::uint16_t kInverseSqrtSeed[48] = {
    32268, 31332, 30474, 29682, 28949, 28268, 27632, 27038, 26481, 25956, 25462, 24994, 24552, 24132, 23733, 23354,
    22992, 22646, 22315, 21999, 21695, 21404, 21124, 20855, 20596, 20346, 20106, 19873, 19649, 19431, 19221, 19018,
    18821, 18630, 18444, 18264, 18090, 17920, 17755, 17594, 17438, 17285, 17137, 16992, 16851, 16714, 16579, 16448};

}  // namespace internal

// sqrt(x) within 0.75 of the exact root (not always the nearest integer: 0.5 of it is the last shift's rounding),
// for x in [1, 2^62]. The mantissa of x (its leading 32 bits after an
// even shift) takes a seed of 1/sqrt, two Newton steps y' = y (3 - a y^2) / 2 (relative error < 2^-22), and
// one residual correction s' = s + (m - s^2) / (2 s), which leaves only the truncations of the shifts.
constexpr std::uint32_t Sqrt(std::uint64_t x) {
  const int shift = LeadingZeros64(x) & ~1;
  const std::uint64_t m = x << shift;                                                 // in [2^62, 2^64)
  const auto a = static_cast<std::uint32_t>(m >> 32);                                 // alpha = a / 2^32 in [1/4, 1)
  std::uint32_t y = std::uint32_t{internal::kInverseSqrtSeed[(a >> 26) - 16]} << 15;  // Q29, 1/sqrt(alpha)
  for (int i = 0; i < 2; ++i) {
    const auto y2 = static_cast<std::uint32_t>((std::uint64_t{y} * y) >> 30);       // Q28
    const auto ay2 = static_cast<std::uint32_t>((std::uint64_t{a} * y2) >> 32);     // Q28, close to 1
    y = static_cast<std::uint32_t>((std::uint64_t{y} * ((3u << 28) - ay2)) >> 29);  // Q29
  }
  // half = sqrt(m) / 2 = sqrt(alpha) 2^31 = alpha y 2^31, in [2^30, 2^31); y = 2^60 / half.
  auto half = static_cast<std::uint32_t>((std::uint64_t{a} * y) >> 30);
  const std::int64_t residual = static_cast<std::int64_t>((m >> 2) - std::uint64_t{half} * half);  // |.| < 2^41
  half += static_cast<std::uint32_t>(
      ((static_cast<std::int64_t>(static_cast<std::int32_t>(residual >> 12)) * y) + (std::int64_t{1} << 48)) >> 49);
  // sqrt(x) = 2 half / 2^(shift / 2).
  const int right = shift / 2 - 1;
  if (right < 0) return half << 1;
  if (right == 0) return half;
  return ((half >> (right - 1)) + 1) >> 1;
}

}  // namespace cdpr::fixed_point
