// python-can's udp_multicast datagram: msgpack.packb(dict, use_bin_type=True) of exactly 11 keys in this
// order: timestamp (float64), arbitration_id, is_extended_id, is_remote_frame, is_error_frame, channel (nil),
// dlc (the data length in bytes), data (bin), is_fd, bitrate_switch, error_state_indicator.
// Written by hand so the bytes equal python's own packing (float64 0xcb, smallest integer forms).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "hal/can_frame.h"

namespace cdpr::hal::host {

// The largest datagram EncodePythonCan produces (64 data bytes, long keys): well under one UDP packet.
inline constexpr std::size_t kMaxPythonCanDatagram = 256;

// Writes the datagram of `frame` with `timestamp_s` into `out` and returns its size.
std::size_t EncodePythonCan(const CanFrame& frame, double timestamp_s, std::uint8_t (&out)[kMaxPythonCanDatagram]);

// Parses a datagram (keys in any order, any msgpack integer or float form python could send). Returns false
// with a reason for what python-can itself would refuse (unknown key, data as str, dlc != len(data),
// standard id >= 0x800) and for error frames (not CAN traffic for the HAL).
bool DecodePythonCan(const std::uint8_t* datagram, std::size_t size, CanFrame& frame, double& timestamp_s,
                     std::string* reason = nullptr);

}  // namespace cdpr::hal::host
