#include "fixed_point/q_format.h"

#include <cmath>
#include <limits>

#include "gtest/gtest.h"

namespace cdpr::fixed_point {
namespace {

TEST(QFormat, RoundsToNearestStep) {
  EXPECT_EQ(Q16_16::FromFloat(1.0f).raw(), 65536);
  EXPECT_EQ(Q16_16::FromFloat(-1.0f).raw(), -65536);
  // 0.4 and 0.6 of a step round down and up; a half step rounds away from zero.
  EXPECT_EQ(Q16_16::FromFloat(0.4f / 65536.0f).raw(), 0);
  EXPECT_EQ(Q16_16::FromFloat(0.6f / 65536.0f).raw(), 1);
  EXPECT_EQ(Q16_16::FromFloat(0.5f / 65536.0f).raw(), 1);
  EXPECT_EQ(Q16_16::FromFloat(-0.5f / 65536.0f).raw(), -1);
  EXPECT_EQ(Q16_16::FromFloat(-0.6f / 65536.0f).raw(), -1);
}

TEST(QFormat, RoundTripWithinHalfAStep) {
  for (int i = -2430; i < 2430; ++i) {
    const float v = 12.345f * float(i);
    const float back = Q16_16::FromFloat(v).ToFloat();
    EXPECT_LE(std::fabs(back - v), 0.5f * Q16_16::kResolution + std::fabs(v) * 1e-7f) << v;
  }
}

TEST(QFormat, SaturatesInsteadOfWrapping) {
  ConversionResult r{};
  EXPECT_EQ(Q16_16::FromFloat(40000.0f, &r).raw(), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(r, ConversionResult::kSaturatedHigh);
  EXPECT_EQ(Q16_16::FromFloat(-40000.0f, &r).raw(), std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(r, ConversionResult::kSaturatedLow);
  EXPECT_EQ(Q16_16::FromFloat(std::numeric_limits<float>::infinity(), &r).raw(),
            std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(r, ConversionResult::kSaturatedHigh);
  // The largest float below 2^15 still fits; one step above the top saturates.
  EXPECT_EQ(AngleQ3_12::FromFloat(7.99999f, &r).raw(), 32767);
  EXPECT_EQ(AngleQ3_12::FromFloat(-9.0f, &r).raw(), -32768);
  EXPECT_EQ(r, ConversionResult::kSaturatedLow);
  EXPECT_EQ(TensionQ16_10::FromFloat(-1.0f, &r).raw(), 0u);
  EXPECT_EQ(r, ConversionResult::kSaturatedLow);
}

TEST(QFormat, NanIsZeroAndReported) {
  ConversionResult r{};
  EXPECT_EQ(Q16_16::FromFloat(std::numeric_limits<float>::quiet_NaN(), &r).raw(), 0);
  EXPECT_EQ(r, ConversionResult::kNotANumber);
}

TEST(QFormat, DocumentedRanges) {
  EXPECT_FLOAT_EQ(Q16_16::Min(), -32768.0f);
  EXPECT_NEAR(Q16_16::Max(), 32768.0f, 1e-3f);
  EXPECT_FLOAT_EQ(AngleQ3_12::Min(), -8.0f);
  EXPECT_FLOAT_EQ(AngleQ3_12::kResolution, 1.0f / 4096.0f);
}

}  // namespace
}  // namespace cdpr::fixed_point
