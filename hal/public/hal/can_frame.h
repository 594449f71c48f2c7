// One CAN frame, classic or FD, as the controller hands it over. Fixed size (no heap): 64 data bytes always.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace cdpr::hal {

inline constexpr std::uint32_t kMaxStandardId = 0x7FF;
inline constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;
inline constexpr std::size_t kMaxClassicDataBytes = 8;
inline constexpr std::size_t kMaxFdDataBytes = 64;

struct CanFrame {
  std::uint32_t id = 0;                // 11-bit (standard) or 29-bit (extended) identifier, no flag bits
  std::uint8_t size = 0;               // data length in bytes: 0..8 classic; 0..8,12,16,20,24,32,48,64 FD
  bool extended = false;               // 29-bit identifier
  bool fd = false;                     // CAN FD frame
  bool bitrate_switch = false;         // FD only: data phase at the data bit rate
  bool error_state_indicator = false;  // FD only: the sender is error passive
  bool remote = false;                 // classic remote request (no data); the project's protocol never uses it
  std::int64_t timestamp_ns = 0;       // receive time on the receiver's clock (0 when not known)
  std::array<std::uint8_t, kMaxFdDataBytes> data{};
};

// The data sizes an FD frame can have (the DLC codes 9..15 map to 12..64 bytes, ISO 11898-1:2015).
constexpr bool IsValidFdSize(std::size_t size) {
  return size <= 8 || size == 12 || size == 16 || size == 20 || size == 24 || size == 32 || size == 48 || size == 64;
}

// Checks a frame's header against the rules of the bus (what every backend rejects before sending).
constexpr bool IsWellFormed(const CanFrame& frame) {
  if (frame.id > (frame.extended ? kMaxExtendedId : kMaxStandardId)) return false;
  if (frame.fd) return !frame.remote && IsValidFdSize(frame.size);
  return frame.size <= kMaxClassicDataBytes && !frame.bitrate_switch && !frame.error_state_indicator;
}

// The DLC code (0..15) of a data size; for sizes an FD frame cannot have, the next larger one.
constexpr std::uint8_t DlcOfSize(std::size_t size) {
  if (size <= 8) return static_cast<std::uint8_t>(size);
  if (size <= 12) return 9;
  if (size <= 16) return 10;
  if (size <= 20) return 11;
  if (size <= 24) return 12;
  if (size <= 32) return 13;
  if (size <= 48) return 14;
  return 15;
}

}  // namespace cdpr::hal
