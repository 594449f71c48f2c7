// CAN controller: send and receive classic and FD frames, acceptance filters, bus state and error counters.
// Non-blocking by design: Receive() returns kUnavailable when nothing is pending; Poll() waits with a timeout
// (a host simulator in lockstep polls with timeout 0, a real-time one with the cycle's remaining time).
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/can_frame.h"
#include "hal/status.h"

namespace cdpr::hal {

// A frame is accepted when (frame.id & mask) == (id & mask) and its id kind (standard/extended) matches.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;  // 0: accept every id of this kind
  bool extended = false;
};

// ISO 11898-1 fault confinement states.
enum class CanBusState : std::uint8_t {
  kErrorActive = 0,  // normal
  kErrorWarning,     // an error counter >= 96
  kErrorPassive,     // an error counter >= 128
  kBusOff,           // transmit error counter > 255: the controller no longer takes part
  kStopped,          // not started / closed
};

struct CanBusStatus {
  CanBusState state = CanBusState::kStopped;
  std::uint8_t tx_error_count = 0;      // TEC (saturated at 255)
  std::uint8_t rx_error_count = 0;      // REC (saturated at 255)
  std::uint32_t rx_overflow_count = 0;  // frames lost because the receive queue was full
  std::uint32_t tx_dropped_count = 0;   // frames the backend could not send
  std::uint32_t rx_frame_count = 0;
  std::uint32_t tx_frame_count = 0;
};

class Can {
 public:
  // Queues one frame for transmission. kInvalidArgument for a malformed frame (see IsWellFormed),
  // kUnimplemented for an FD frame on a classic-only bus, kResourceExhausted when the transmit queue is full,
  // kFailedPrecondition when bus off or stopped.
  Status Send(const CanFrame& frame) {
    if (!IsWellFormed(frame)) return Status::kInvalidArgument;
    if (frame.fd && !SupportsFd()) return Status::kUnimplemented;
    return DoSend(frame);
  }

  // Takes the oldest accepted frame. kUnavailable when none is pending. Never blocks.
  Status Receive(CanFrame& frame) { return DoReceive(frame); }

  // Waits until a frame is pending (kOk) or timeout_ns has passed (kDeadlineExceeded). 0 only checks.
  Status Poll(std::int64_t timeout_ns) { return DoPoll(timeout_ns < 0 ? 0 : timeout_ns); }

  // Replaces the acceptance filters; an empty list accepts every frame. kResourceExhausted when the
  // controller has fewer filter slots than `count`.
  Status SetFilters(const CanFilter* filters, std::size_t count) {
    if (count > 0 && filters == nullptr) return Status::kInvalidArgument;
    return DoSetFilters(filters, count);
  }

  CanBusStatus GetBusStatus() const { return DoGetBusStatus(); }
  bool SupportsFd() const { return DoSupportsFd(); }

 protected:
  // Never deleted through the interface (no heap): non-virtual, so no vtable references operator delete.
  ~Can() = default;

 private:
  virtual Status DoSend(const CanFrame& frame) = 0;
  virtual Status DoReceive(CanFrame& frame) = 0;
  virtual Status DoPoll(std::int64_t timeout_ns) = 0;
  virtual Status DoSetFilters(const CanFilter* filters, std::size_t count) = 0;
  virtual CanBusStatus DoGetBusStatus() const = 0;
  virtual bool DoSupportsFd() const = 0;
};

// The filter rule every backend applies (software backends call it, hardware ones program the same rule).
constexpr bool FilterAccepts(const CanFilter* filters, std::size_t count, const CanFrame& frame) {
  if (count == 0) return true;
  for (std::size_t i = 0; i < count; ++i) {
    const CanFilter& f = filters[i];
    if (f.extended == frame.extended && (frame.id & f.mask) == (f.id & f.mask)) return true;
  }
  return false;
}

}  // namespace cdpr::hal
