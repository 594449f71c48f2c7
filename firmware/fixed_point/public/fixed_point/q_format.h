// Binary fixed-point numbers for what crosses the wire and what comes from sensors.
// Q<Storage, FractionBits>: value = raw / 2^FractionBits. Conversion from float rounds to nearest (ties away
// from zero) and saturates at the type's range; NaN converts to zero and is reported, never a silent garbage.
// The range of each alias is documented beside it.
#pragma once

#include <cstdint>
#include <limits>
#include <type_traits>

namespace cdpr::fixed_point {

enum class ConversionResult : std::uint8_t {
  kExact = 0,     // in range (rounded to the nearest step)
  kSaturatedHigh, // above the largest representable value: clamped to it
  kSaturatedLow,  // below the smallest: clamped to it
  kNotANumber,    // NaN: zero
};

template <typename Storage, int FractionBits>
class Q {
  static_assert(std::is_integral_v<Storage>, "Q needs an integer storage type");
  static_assert(FractionBits >= 0 && FractionBits < int(8 * sizeof(Storage)), "fraction bits out of range");

 public:
  using storage_type = Storage;
  static constexpr int kFractionBits = FractionBits;
  // 2^FractionBits as a float: the scale between raw steps and the value.
  static constexpr float kScale = float(std::uint64_t{1} << FractionBits);
  static constexpr float kResolution = 1.0f / kScale;

  constexpr Q() = default;
  static constexpr Q FromRaw(Storage raw) { return Q(raw); }

  static constexpr float Min() { return float(std::numeric_limits<Storage>::min()) / kScale; }
  static constexpr float Max() { return float(std::numeric_limits<Storage>::max()) / kScale; }

  // Round to nearest, saturating. `result` (optional) tells whether the value was clamped or NaN.
  static constexpr Q FromFloat(float value, ConversionResult* result = nullptr) {
    ConversionResult r = ConversionResult::kExact;
    Storage raw = 0;
    if (value != value) {
      r = ConversionResult::kNotANumber;
    } else {
      // Compare in double: float(INT32_MAX) rounds up to 2^31 and would let an overflowing cast through.
      const double scaled = double(value) * double(kScale);
      constexpr double kHigh = double(std::numeric_limits<Storage>::max());
      constexpr double kLow = double(std::numeric_limits<Storage>::min());
      if (scaled >= kHigh + 0.5) {
        raw = std::numeric_limits<Storage>::max();
        r = ConversionResult::kSaturatedHigh;
      } else if (scaled <= kLow - 0.5) {
        raw = std::numeric_limits<Storage>::min();
        r = ConversionResult::kSaturatedLow;
      } else {
        const double rounded = scaled >= 0.0 ? scaled + 0.5 : scaled - 0.5;
        double clamped = rounded > kHigh ? kHigh : rounded;
        clamped = clamped < kLow ? kLow : clamped;
        raw = static_cast<Storage>(clamped);  // truncation of the offset value = round half away from zero
      }
    }
    if (result != nullptr) *result = r;
    return Q(raw);
  }

  constexpr float ToFloat() const { return float(raw_) / kScale; }
  constexpr Storage raw() const { return raw_; }

  friend constexpr bool operator==(Q a, Q b) { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(Q a, Q b) { return a.raw_ != b.raw_; }

 private:
  constexpr explicit Q(Storage raw) : raw_(raw) {}
  Storage raw_ = 0;
};

// General purpose: range [-32768, 32768), resolution 1.5e-5.
using Q16_16 = Q<std::int32_t, 16>;
// Cable length in m: range [-32768, 32768) m, resolution 15 um (finer than any winch encoder step here).
using LengthQ16_16 = Q16_16;
// Angle in rad: range [-4, 4) rad, resolution 1.2e-4 rad (0.007 deg), 16 bits on the wire.
using AngleQ3_12 = Q<std::int16_t, 12>;
// Tension in N: range [0, 65536) N, resolution 1/1024 N... stored unsigned, 26 bits used up to 65535 N.
using TensionQ16_10 = Q<std::uint32_t, 10>;

}  // namespace cdpr::fixed_point
