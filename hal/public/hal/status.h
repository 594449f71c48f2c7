// Status codes every HAL call returns. Names follow Pigweed's / absl's canonical codes so that a reader knows
// what each one means without reading the backend; only the subset the HAL needs is defined.
#pragma once

#include <cstdint>

namespace cdpr::hal {

enum class [[nodiscard]] Status : std::uint8_t{
    kOk = 0,
    kInvalidArgument,     // the caller passed a value the device cannot accept (bad id, size, NaN command)
    kOutOfRange,          // a reading or command outside the device's range
    kUnavailable,         // nothing there right now (no frame received, no new sample); try again later
    kDeadlineExceeded,    // a wait with a timeout ran out
    kResourceExhausted,   // a queue or table is full (transmit queue, filter bank, storage)
    kFailedPrecondition,  // the device is not in a state that allows the call (not enabled, bus off)
    kNotFound,            // no such parameter key / interface
    kDataLoss,            // a sample or frame was corrupt or lost
    kUnimplemented,       // the backend does not support this (FD frames on a classic controller)
    kInternal,            // the backend failed (OS error); its own diagnostics say more
};

// Every enum of the project prints the same way: a constexpr Name() overload next to the enum (found by
// argument-dependent lookup, so `Name(status)` prints any of them; the DBC's enums get theirs from
// firmware/protocol/generate_codec.py), a switch over every enumerator (-Wswitch flags a missing one) and
// "unknown" for a value outside the enum.
constexpr const char* Name(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kInvalidArgument: return "invalid_argument";
    case Status::kOutOfRange: return "out_of_range";
    case Status::kUnavailable: return "unavailable";
    case Status::kDeadlineExceeded: return "deadline_exceeded";
    case Status::kResourceExhausted: return "resource_exhausted";
    case Status::kFailedPrecondition: return "failed_precondition";
    case Status::kNotFound: return "not_found";
    case Status::kDataLoss: return "data_loss";
    case Status::kUnimplemented: return "unimplemented";
    case Status::kInternal: return "internal";
  }
  return "unknown";
}

}  // namespace cdpr::hal
