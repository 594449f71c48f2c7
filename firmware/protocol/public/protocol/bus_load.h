// Worst-case length of a frame on the wire, bit stuffing included, for the bus-load budget (docs/protocol.md)
// and for the simulator's measured load. Classic frames follow Linux include/linux/can/length.h
// (11-bit id, 8 bytes: 135 bits). For CAN FD the same rule is applied to ISO 11898-1:2015's frame:
// dynamic stuffing up to the end of the data field, then the stuff-bit count and CRC with their fixed
// stuff bits (one every 4 bits), then the unstuffed tail.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/can_frame.h"

namespace cdpr::protocol {

struct FrameBits {
  std::uint32_t nominal_bits = 0;  // at the nominal (arbitration) bit rate
  std::uint32_t data_bits = 0;     // at the data bit rate: only FD frames with bit-rate switching
};

namespace bus_load_internal {
// CRC delimiter, ACK slot, ACK delimiter, 7 bits end of frame, 3 bits intermission: never stuffed.
inline constexpr std::uint32_t kTailBits = 13;
// Worst case: after the first bit, one stuff bit per 4 bits (alternating runs of 5 = 4 + the stuff bit).
constexpr std::uint32_t DynamicStuffBits(std::uint32_t bits) { return bits == 0 ? 0 : (bits - 1) / 4; }
}  // namespace bus_load_internal

constexpr FrameBits WorstCaseBits(std::size_t data_bytes, bool extended, bool fd, bool bitrate_switch) {
  using namespace bus_load_internal;
  const std::uint32_t data = static_cast<std::uint32_t>(8 * data_bytes);
  FrameBits bits;
  if (!fd) {
    // SOF, id (11 | 11+SRR+IDE+18), RTR, IDE | r1, r0, DLC, data, CRC-15: all subject to stuffing.
    const std::uint32_t header = extended ? 39 : 19;
    const std::uint32_t stuffed = header + data + 15;
    bits.nominal_bits = stuffed + DynamicStuffBits(stuffed) + kTailBits;
    return bits;
  }
  // Arbitration phase: SOF, id (11 | 11+SRR+IDE+18), RRS, IDE, FDF, res, BRS.
  const std::uint32_t arbitration = extended ? 36 : 17;
  const std::uint32_t arbitration_with_brs = arbitration + 1;
  // Data phase: ESI, DLC, data (dynamically stuffed), then stuff count (4) + CRC-17/21 with fixed stuff bits.
  const std::uint32_t dynamic = arbitration_with_brs + 5 + data;
  const std::uint32_t crc = data_bytes > 16 ? 21 : 17;
  const std::uint32_t fixed_field = 4 + crc;
  const std::uint32_t fixed_stuff = (fixed_field + 3) / 4;
  const std::uint32_t arbitration_total = arbitration_with_brs + DynamicStuffBits(arbitration_with_brs);
  const std::uint32_t data_phase = dynamic + DynamicStuffBits(dynamic) - arbitration_total + fixed_field + fixed_stuff;
  if (bitrate_switch) {
    bits.nominal_bits = arbitration_total + kTailBits;
    bits.data_bits = data_phase;
  } else {
    bits.nominal_bits = arbitration_total + data_phase + kTailBits;
  }
  return bits;
}

constexpr FrameBits WorstCaseBits(const hal::CanFrame& frame) {
  // An FD frame's data field is as long as its DLC says (sizes between the DLC steps are padded).
  std::size_t bytes = frame.size;
  if (frame.fd) {
    constexpr std::uint8_t kFdBytes[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
    bytes = kFdBytes[hal::DlcOfSize(frame.size)];
  }
  return WorstCaseBits(bytes, frame.extended, frame.fd, frame.fd && frame.bitrate_switch);
}

// Time on the wire in ns (rounded up) at the given bit rates (bit/s, > 0).
constexpr std::int64_t WorstCaseDurationNs(const FrameBits& bits, std::uint32_t nominal_bitrate,
                                           std::uint32_t data_bitrate) {
  const std::int64_t nominal = (std::int64_t{bits.nominal_bits} * 1000000000 + nominal_bitrate - 1) / nominal_bitrate;
  const std::int64_t data =
      bits.data_bits == 0 ? 0 : (std::int64_t{bits.data_bits} * 1000000000 + data_bitrate - 1) / data_bitrate;
  return nominal + data;
}

}  // namespace cdpr::protocol
