// The winch's states and every way between them, in one table: the table of docs/winch_firmware.md
// ("States"), which state_machine_test.cc reads and compares with this one. The table says where an event
// leads; the controller's guards say whether it may (a start needs valid measurements and a live
// coordinator, a reset a valid configuration and no latched drive fault), and its entry actions do the
// stopping and starting. Frame handlers only request a command; the controller applies it once per cycle.
#pragma once

#include <cstddef>
#include <cstdint>

#include "protocol/frames.h"
#include "winch/fault.h"

namespace cdpr::winch {

using protocol::StateCommandCode;
using protocol::WinchState;

// The commands of the protocol, the two classes of fault, and the end of the boot cycle.
enum class StateEvent : std::uint8_t {
  kEnterOperational = 0,
  kEnterPreOperational,
  kHold,
  kResetFault,
  kResetNode,
  kHoldFault,  // IsHoldFault: the cause is outside the winch or may pass
  kFault,      // every other fault code
  kBooted,     // the boot cycle loaded the configuration
};
inline constexpr std::size_t kStateEventCount = 8;
inline constexpr std::size_t kWinchStateCount = 5;  // boot .. fault, protocol::WinchState's values

// No transition: a command is refused (and counted), a fault leaves the state as it is (the first cause
// stays the reported one).
inline constexpr WinchState kNoTransition = static_cast<WinchState>(0xFF);

namespace state_table {
inline constexpr WinchState B = WinchState::kBoot;
inline constexpr WinchState P = WinchState::kPreOperational;
inline constexpr WinchState O = WinchState::kOperational;
inline constexpr WinchState H = WinchState::kHold;
inline constexpr WinchState F = WinchState::kFault;
inline constexpr WinchState N = kNoTransition;

// kTransitions[event][from]; columns: boot, pre-operational, operational, hold, fault. Boot lasts the one
// cycle that loads the configuration (-> pre-operational, then fault parameter_invalid when it does not
// validate); a drive that refuses the boot's stop commands faults it.
inline constexpr WinchState kTransitions[kStateEventCount][kWinchStateCount] = {
    //               boot pre  oper hold fault
    /* EnterOperational    */ {N, O, N, O, N},
    /* EnterPreOperational */ {N, N, P, P, N},
    /* Hold                */ {N, N, H, N, N},
    /* ResetFault          */ {N, N, N, N, P},
    /* ResetNode           */ {N, B, N, B, B},
    /* hold fault          */ {N, H, H, N, N},
    /* fault               */ {F, F, F, F, N},
    /* booted              */ {P, N, N, N, N},
};
}  // namespace state_table

// Where `event` leads from `from`; kNoTransition when nowhere.
constexpr WinchState NextState(WinchState from, StateEvent event) {
  const auto f = static_cast<std::size_t>(from);
  const auto e = static_cast<std::size_t>(event);
  if (f >= kWinchStateCount || e >= kStateEventCount) return kNoTransition;
  return state_table::kTransitions[e][f];
}

// The event of a protocol command; false for kNone and codes the protocol does not define. A switch without
// a default: a command added to the DBC fails the build (-Wswitch) until it has its event here.
constexpr bool EventOf(StateCommandCode code, StateEvent& event) {
  switch (code) {
    case StateCommandCode::kNone: return false;
    case StateCommandCode::kEnterOperational: event = StateEvent::kEnterOperational; return true;
    case StateCommandCode::kEnterPreOperational: event = StateEvent::kEnterPreOperational; return true;
    // settle_and_hold is the same transition; the controller settles the drum before its entry action
    // (BeginSettle).
    case StateCommandCode::kHold:
    case StateCommandCode::kSettleAndHold: event = StateEvent::kHold; return true;
    case StateCommandCode::kResetFault: event = StateEvent::kResetFault; return true;
    case StateCommandCode::kResetNode: event = StateEvent::kResetNode; return true;
  }
  return false;
}

constexpr StateEvent EventOf(FaultCode code) { return IsHoldFault(code) ? StateEvent::kHoldFault : StateEvent::kFault; }

}  // namespace cdpr::winch
