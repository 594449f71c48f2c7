// Every signal's range limits: values beyond a signal's DBC range are clamped to it (and reported), never
// wrapped into a small or opposite value.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "protocol/frame_catalog.h"
#include "protocol/frames.h"

namespace cdpr::protocol {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

TEST(Saturation, SetpointLengthAndTensionClampAtTheirRange) {
  hal::CanFrame f;
  WinchSetpoint back;
  std::uint8_t node = 0;
  // 200 m is 20000000 steps: in 24 bits it would wrap to 3222784 steps (32.2 m) without saturation.
  ASSERT_EQ(Encode(WinchSetpoint{200.0f, 20000.0f, 0}, 1, f), hal::Status::kOutOfRange);
  ASSERT_EQ(Decode(f, back, node), hal::Status::kOk);
  EXPECT_FLOAT_EQ(back.unstrained_length_m, 167.77215f);
  EXPECT_FLOAT_EQ(back.horizontal_tension_n, 13107.1f);
  ASSERT_EQ(Encode(WinchSetpoint{-0.001f, -5.0f, 0}, 1, f), hal::Status::kOutOfRange);
  ASSERT_EQ(Decode(f, back, node), hal::Status::kOk);
  EXPECT_EQ(back.unstrained_length_m, 0.0f);
  EXPECT_EQ(back.horizontal_tension_n, 0.0f);
}

TEST(Saturation, SignedSlopeClampsAtBothEnds) {
  hal::CanFrame f;
  WinchFeedback back;
  std::uint8_t node = 0;
  WinchFeedback fb;
  fb.slope_rad = 2.0f;  // beyond +1.6382
  ASSERT_EQ(Encode(fb, 1, f), hal::Status::kOutOfRange);
  ASSERT_EQ(Decode(f, back, node), hal::Status::kOk);
  EXPECT_FLOAT_EQ(back.slope_rad, 1.6382f);
  fb.slope_rad = -3.0f;
  ASSERT_EQ(Encode(fb, 1, f), hal::Status::kOutOfRange);
  ASSERT_EQ(Decode(f, back, node), hal::Status::kOk);
  EXPECT_FLOAT_EQ(back.slope_rad, -1.6384f);
}

TEST(Saturation, CountersClampInsteadOfWrapping) {
  hal::CanFrame f;
  WinchFeedback fb;
  fb.sequence = 16;  // a 4-bit field: wrapping would give 0
  ASSERT_EQ(Encode(fb, 1, f), hal::Status::kOutOfRange);
  WinchFeedback back;
  std::uint8_t node = 0;
  ASSERT_EQ(Decode(f, back, node), hal::Status::kOk);
  EXPECT_EQ(back.sequence, 15);
}

TEST(Saturation, NaNBecomesTheInRangeValueNearestZero) {
  hal::CanFrame f;
  WinchFeedback fb;
  fb.unstrained_length_m = 3.0f;
  fb.tension_n = kNaN;
  fb.slope_rad = kNaN;
  ASSERT_EQ(Encode(fb, 1, f), hal::Status::kOutOfRange);
  WinchFeedback back;
  std::uint8_t node = 0;
  ASSERT_EQ(Decode(f, back, node), hal::Status::kOk);
  EXPECT_EQ(back.tension_n, 0.0f);
  EXPECT_EQ(back.slope_rad, 0.0f);
  EXPECT_EQ(back.unstrained_length_m, 3.0f);
}

TEST(Saturation, RoundsToTheNearestStep) {
  hal::CanFrame f;
  WinchSetpoint back;
  std::uint8_t node = 0;
  ASSERT_EQ(Encode(WinchSetpoint{1.000004f, 10.04f, 0}, 1, f), hal::Status::kOk);
  ASSERT_EQ(Decode(f, back, node), hal::Status::kOk);
  EXPECT_EQ(back.unstrained_length_m, 1.0f);
  EXPECT_EQ(back.horizontal_tension_n, 10.0f);
  ASSERT_EQ(Encode(WinchSetpoint{1.000006f, 10.06f, 0}, 1, f), hal::Status::kOk);
  ASSERT_EQ(Decode(f, back, node), hal::Status::kOk);
  EXPECT_EQ(back.unstrained_length_m, 1.00001f);
  EXPECT_EQ(back.horizontal_tension_n, 10.1f);
}

// The rounding of every scaled signal (codec::RoundSaturate) at its exact edges: ties go away from zero,
// and a value counts as clamped from half a step beyond the range on, not before.
TEST(Saturation, TiesRoundAwayFromZeroAndClampingStartsHalfAStepOut) {
  bool clamped = false;
  EXPECT_EQ(codec::RoundSaturate(2.5f, -100, 100, clamped), 3);
  EXPECT_EQ(codec::RoundSaturate(-2.5f, -100, 100, clamped), -3);
  EXPECT_EQ(codec::RoundSaturate(std::nextafter(2.5f, 0.0f), -100, 100, clamped), 2);
  EXPECT_EQ(codec::RoundSaturate(std::nextafter(-2.5f, 0.0f), -100, 100, clamped), -2);
  EXPECT_FALSE(clamped);
  EXPECT_EQ(codec::RoundSaturate(100.49f, -100, 100, clamped), 100);
  EXPECT_EQ(codec::RoundSaturate(-100.49f, -100, 100, clamped), -100);
  EXPECT_FALSE(clamped);
  EXPECT_EQ(codec::RoundSaturate(100.5f, -100, 100, clamped), 100);
  EXPECT_TRUE(clamped);
  clamped = false;
  EXPECT_EQ(codec::RoundSaturate(-100.5f, -100, 100, clamped), -100);
  EXPECT_TRUE(clamped);
}

// Every non-float signal of every message, through the catalog: a value far above its maximum decodes to
// the maximum and one far below its minimum to the minimum, with kOutOfRange reported; the other signals
// keep their in-range value.
TEST(Saturation, EverySignalOfEveryMessage) {
  int checked = 0;
  for (const catalog::MessageInfo& info : catalog::kMessages) {
    for (std::size_t s = 0; s < info.signal_count; ++s) {
      const catalog::SignalInfo& sig = info.signals[s];
      if (sig.is_float) continue;
      for (int side = 0; side < 2; ++side) {
        // An unsigned integer field whose C++ type cannot hold the out-of-range value has nothing to clamp.
        if (sig.scale == 1.0 && sig.offset == 0.0 && !sig.is_signed) {
          const double type_max = sig.length == 1    ? 1.0
                                  : sig.length <= 8  ? 255.0
                                  : sig.length <= 16 ? 65535.0
                                                     : 4294967295.0;
          if (side == 0 && sig.maximum >= type_max) continue;
          if (side == 1 && sig.minimum <= 0.0) continue;
        }
        std::vector<double> values(info.signal_count);
        for (std::size_t i = 0; i < info.signal_count; ++i) {
          values[i] = info.signals[i].is_float ? 0.5 : info.signals[i].minimum;
        }
        const double span = sig.maximum - sig.minimum;
        values[s] =
            side == 0 ? sig.maximum + 3.0 * span + 10.0 * sig.scale : sig.minimum - 3.0 * span - 10.0 * sig.scale;
        AnyMessage message;
        message.kind = info.kind;
        message.node = info.first_node;
        catalog::SetSignals(message, values.data());
        hal::CanFrame f;
        ASSERT_EQ(catalog::EncodeAny(message, f), hal::Status::kOutOfRange) << info.name << "." << sig.name;
        AnyMessage back;
        ASSERT_EQ(DecodeAny(f, back), hal::Status::kOk);
        std::vector<double> decoded(info.signal_count);
        catalog::GetSignals(back, decoded.data());
        const double expected = side == 0 ? sig.maximum : sig.minimum;
        EXPECT_NEAR(decoded[s], expected, 1e-6 * std::fabs(expected) + 1e-9) << info.name << "." << sig.name;
        for (std::size_t i = 0; i < info.signal_count; ++i) {
          if (i == s) continue;
          EXPECT_NEAR(decoded[i], values[i], 1e-6) << info.name << "." << info.signals[i].name;
        }
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 20);  // every scaled signal at both ends, every narrow integer at its top
}

}  // namespace
}  // namespace cdpr::protocol
