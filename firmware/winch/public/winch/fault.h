// What the winch does about each fault code of the protocol (docs/cdpr.dbc, protocol::FaultCode), and how
// often each was raised. The codes themselves are the protocol's: one list for the bus and the firmware.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "protocol/frames.h"

namespace cdpr::winch {

using protocol::FaultCode;

// Hold: brake on, drive enabled, resumes on the coordinator's start command (the cause is outside the
// winch or may pass). Everything else is a fault: drive off until a reset command.
constexpr bool IsHoldFault(FaultCode code) {
  return code == FaultCode::kSetpointTimeout || code == FaultCode::kCoordinatorHeartbeatLost ||
         code == FaultCode::kSlackCable || code == FaultCode::kOverTension || code == FaultCode::kSetpointOutOfRange ||
         code == FaultCode::kBusOff;
}

// The tension gauge stopped delivering readings (silent, not finite, its driver's error): what
// gauge_loss_fallback lets the winch go on without. A finite reading out of the gauge's range is not among
// them: below 0 it may be a slack cable read with the gauge's offset, above the range an overload, and the
// winch alone cannot tell either from a broken gauge.
constexpr bool IsTensionGaugeFault(FaultCode code) {
  return code == FaultCode::kTensionSensorStale || code == FaultCode::kTensionNotFinite ||
         code == FaultCode::kTensionSensorFault;
}

// Saturating per-code counters since boot.
class FaultCounters {
 public:
  static constexpr std::size_t kSlots = 64;  // protocol codes are below 64
  void Count(FaultCode code) {
    std::uint16_t& c = counts_[static_cast<std::size_t>(code) % kSlots];
    if (c != 0xFFFF) ++c;
  }
  std::uint16_t count(FaultCode code) const { return counts_[static_cast<std::size_t>(code) % kSlots]; }

 private:
  std::array<std::uint16_t, kSlots> counts_{};
};

// Conditions reported every cycle that do not stop the winch (CycleRecord::warnings, in
// WinchController::last_cycle()). The bus carries the model's as the feedback's and heartbeat's model_valid
// bit, the CAN controller's as the heartbeat's can_error_state.
namespace warning {
inline constexpr std::uint8_t kNuAboveLimit = 1u << 0;     // nu = w xb / tbx (21) above nu_limit
inline constexpr std::uint8_t kEtaAboveLimit = 1u << 1;    // eta = max tension / EA0 (36) above eta_limit
inline constexpr std::uint8_t kMotionLimited = 1u << 2;    // the length reference ran at a speed/accel limit
inline constexpr std::uint8_t kSetpointStale = 1u << 3;    // past the newest setpoint's instant
inline constexpr std::uint8_t kEstimateInvalid = 1u << 4;  // the forward model gave no cable end this cycle
inline constexpr std::uint8_t kCanErrorWarning = 1u << 5;  // the CAN controller is error-warning or error-passive
inline constexpr std::uint8_t kModelInvalidMask = kNuAboveLimit | kEtaAboveLimit | kEstimateInvalid;
}  // namespace warning

}  // namespace cdpr::winch
