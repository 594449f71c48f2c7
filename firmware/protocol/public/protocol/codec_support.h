// The arithmetic the generated codec (frames.h) is made of: little-endian bit fields in a 64-bit word, and
// physical <-> raw conversion that rounds to nearest and saturates instead of wrapping.
// Float only (no double): this runs on a single-precision FPU. Scaled signals are at most 24 bits wide
// (the generator enforces it), so every raw value and raw limit is exact in a float.
#pragma once

#include <cstdint>
#include <cstring>

#include "hal/can_frame.h"

namespace cdpr::protocol::codec {

constexpr std::uint64_t Mask(unsigned length) {
  return length >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << length) - 1u;
}

// Bytes 0..size-1 (size <= 8) of the frame as a little-endian word (Intel byte order, DBC "@1"). On a
// little-endian machine that is one 8-byte copy and a mask (the M4 and x86-64: a byte loop of 64-bit
// shifts costs the M4 about 40 instructions per frame).
inline std::uint64_t LoadWord(const hal::CanFrame& frame, std::uint8_t size) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  std::uint64_t word = 0;
  std::memcpy(&word, frame.data.data(), sizeof word);
  return word & Mask(8u * size);
#else
  std::uint64_t word = 0;
  for (std::uint8_t i = 0; i < size; ++i) word |= std::uint64_t{frame.data[i]} << (8u * i);
  return word;
#endif
}

// Every header field of a classic data frame with an 11-bit id. Field by field on purpose: `frame =
// hal::CanFrame{}` zeroes all 88 bytes, which newlib-nano's memset does one byte at a time (about 350
// instructions on the M4, per frame sent).
inline void SetClassicHeader(std::uint32_t id, std::uint8_t size, hal::CanFrame& frame) {
  frame.id = id;
  frame.size = size;
  frame.extended = false;
  frame.fd = false;
  frame.bitrate_switch = false;
  frame.error_state_indicator = false;
  frame.remote = false;
  frame.timestamp_ns = 0;
}

// Bytes 0..size-1 from the word, size..7 zero: the whole classic payload. The FD-only bytes 8..63 are not
// part of a classic frame (every backend sends `size` bytes) and are not touched.
inline void StoreWord(std::uint64_t word, std::uint8_t size, hal::CanFrame& frame) {
  word &= Mask(8u * size);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  std::memcpy(frame.data.data(), &word, sizeof word);
#else
  for (std::uint8_t i = 0; i < hal::kMaxClassicDataBytes; ++i) {
    frame.data[i] = static_cast<std::uint8_t>(word >> (8u * i));
  }
#endif
}

constexpr std::uint64_t GetUnsigned(std::uint64_t word, unsigned start, unsigned length) {
  return (word >> start) & Mask(length);
}

constexpr std::int64_t GetSigned(std::uint64_t word, unsigned start, unsigned length) {
  const std::uint64_t raw = GetUnsigned(word, start, length);
  const std::uint64_t sign = std::uint64_t{1} << (length - 1u);
  // Two's complement sign extension without relying on implementation-defined shifts.
  return static_cast<std::int64_t>(raw ^ sign) - static_cast<std::int64_t>(sign);
}

constexpr void Put(std::uint64_t& word, unsigned start, unsigned length, std::int64_t raw) {
  word |= (static_cast<std::uint64_t>(raw) & Mask(length)) << start;
}

// Integer fields (counters, enums, flags): clamp to [lo, hi]. `clamped` is set, never cleared.
constexpr std::int64_t SaturateInteger(std::int64_t value, std::int64_t lo, std::int64_t hi, bool& clamped) {
  if (value > hi) {
    clamped = true;
    return hi;
  }
  if (value < lo) {
    clamped = true;
    return lo;
  }
  return value;
}

// x (already in raw steps) to the nearest integer, ties away from zero, clamped to [lo, hi].
// NaN becomes the in-range value nearest to zero and counts as clamped.
constexpr std::int64_t RoundSaturate(float x, std::int64_t lo, std::int64_t hi, bool& clamped) {
  const std::int64_t nearest_zero = lo > 0 ? lo : (hi < 0 ? hi : 0);
  if (x != x) {
    clamped = true;
    return nearest_zero;
  }
  if (!(x < static_cast<float>(hi) + 0.5f)) {
    clamped = true;
    return hi;
  }
  if (!(x > static_cast<float>(lo) - 0.5f)) {
    clamped = true;
    return lo;
  }
  // Toward zero. |x| < 2^24 + 1 here (scaled signals are at most 24 bits), so the int32 conversion is exact
  // and one instruction on the M4; an int64 one is a libgcc call that goes through double (~100).
  std::int32_t t = static_cast<std::int32_t>(x);
  const float fraction = x - static_cast<float>(t);
  if (fraction >= 0.5f) ++t;
  if (fraction <= -0.5f) --t;
  // Rounding of the comparisons above can leave t one step outside; that is rounding, not saturation.
  const std::int64_t rounded = t;
  if (rounded > hi) return hi;
  if (rounded < lo) return lo;
  return rounded;
}

// IEEE-754 binary32 signals (DBC SIG_VALTYPE_ 1) travel bit for bit, NaN included.
inline std::uint32_t FloatBits(float value) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  return bits;
}

inline float FloatFromBits(std::uint64_t bits) {
  const std::uint32_t b32 = static_cast<std::uint32_t>(bits);
  float value = 0.0f;
  std::memcpy(&value, &b32, sizeof value);
  return value;
}

}  // namespace cdpr::protocol::codec
