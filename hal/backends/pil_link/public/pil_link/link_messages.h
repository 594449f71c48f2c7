// The payloads of the processor-in-the-loop link (link_frame.h carries them): what the simulator sends one
// winch image per control tick and what the image answers. Plain structs of HAL types, encoded field by
// field in little-endian order (no struct copies: the two ends are different compilers and ABIs).
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/cable_sensors.h"
#include "hal/can.h"
#include "hal/can_frame.h"
#include "hal/drum_actuator.h"
#include "hal/status.h"
#include "pil_link/link_frame.h"

namespace cdpr::pil_link {

inline constexpr std::size_t kMaxFramesPerTick = 32;  // CAN frames per direction and tick
inline constexpr std::size_t kMaxParameters = 64;

struct Parameter {
  std::uint16_t key = 0;
  float value = 0.0f;
};

// Simulator -> image, once after the image opened the link: its whole configuration.
struct StartMessage {
  std::uint16_t count = 0;
  Parameter parameters[kMaxParameters];
};

// Image -> simulator: the configuration taken (keys the image does not know are counted, not applied).
struct ReadyMessage {
  std::uint8_t node_id = 0;
  std::uint16_t applied = 0;
  std::uint16_t unknown = 0;
};

struct FrameBatch {
  std::uint8_t count = 0;
  hal::CanFrame frames[kMaxFramesPerTick];
};

// Simulator -> image, once per control tick.
struct TickMessage {
  std::int64_t time_ns = 0;
  hal::Status encoder_status = hal::Status::kUnavailable;
  hal::EncoderReading encoder{};
  hal::Status tension_status = hal::Status::kUnavailable;  // kUnavailable also for "no new sample"
  hal::TensionReading tension{};
  hal::Status slope_status = hal::Status::kUnavailable;
  hal::SlopeReading slope{};
  bool drive_fault = false;
  float torque_limit_nm = 0.0f;
  float velocity_limit_rad_per_s = 0.0f;
  hal::CanBusState bus_state = hal::CanBusState::kErrorActive;
  FrameBatch received;  // the frames the winch's CAN controller received since the last tick
};

// What the image counted wrong on the link since it started (every one of them also holds the winch).
struct LinkCounters {
  std::uint32_t bad_magic = 0;
  std::uint32_t bad_version = 0;
  std::uint32_t bad_length = 0;
  std::uint32_t bad_checksum = 0;
  std::uint32_t out_of_sequence = 0;
  std::uint32_t malformed = 0;  // a good frame whose payload does not parse, or of an unexpected type
  std::uint32_t time_gaps = 0;  // a tick whose time is not one control period after the last
  std::uint32_t Total() const {
    return bad_magic + bad_version + bad_length + bad_checksum + out_of_sequence + malformed + time_gaps;
  }
};

// Image -> simulator, once per tick message (also for a bad one: then stepped is false).
struct TickReplyMessage {
  std::uint32_t answers_sequence = 0;  // the sequence number of the tick frame this answers
  bool stepped = false;                // the controller ran one cycle on this tick's inputs
  bool enabled = false;
  bool brake_engaged = true;
  hal::DrumCommandMode mode = hal::DrumCommandMode::kVelocity;
  float command = 0.0f;
  std::uint8_t state = 0;  // protocol::WinchState
  std::uint8_t fault = 0;  // protocol::FaultCode
  float target_length_m = 0.0f;
  float reference_length_m = 0.0f;
  float drum_velocity_rad_per_s = 0.0f;
  float nu = 0.0f;
  float eta = 0.0f;
  std::uint32_t deadline_misses = 0;
  std::uint32_t step_instructions = 0;  // of the controller's Step under QEMU -icount shift=0 (40 per count)
  LinkCounters link;
  FrameBatch sent;  // the frames the controller sent in this cycle
};

// Each returns the payload size written into `out` (0: does not fit), or false for a payload that does not
// parse exactly (short, trailing bytes, a count or frame size out of range).
std::size_t Encode(const StartMessage& m, std::uint8_t* out, std::size_t capacity);
std::size_t Encode(const ReadyMessage& m, std::uint8_t* out, std::size_t capacity);
std::size_t Encode(const TickMessage& m, std::uint8_t* out, std::size_t capacity);
std::size_t Encode(const TickReplyMessage& m, std::uint8_t* out, std::size_t capacity);
[[nodiscard]] bool Decode(const std::uint8_t* data, std::size_t size, StartMessage& m);
[[nodiscard]] bool Decode(const std::uint8_t* data, std::size_t size, ReadyMessage& m);
[[nodiscard]] bool Decode(const std::uint8_t* data, std::size_t size, TickMessage& m);
[[nodiscard]] bool Decode(const std::uint8_t* data, std::size_t size, TickReplyMessage& m);

}  // namespace cdpr::pil_link
