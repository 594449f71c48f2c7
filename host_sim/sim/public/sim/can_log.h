// The bus traffic of a run as a can-utils candump log (`candump -l` format, read by canplayer, log2asc and
// python-can's can.LogReader / CanutilsLogReader): one line per frame,
//   (SSSSSSSSSS.UUUUUU) IFACE ID#DATA          classic (ID: 3 hex digits, or 8 for a 29-bit id)
//   (SSSSSSSSSS.UUUUUU) IFACE ID##FDATA        CAN FD (F: flags nibble, 1 = bit rate switch, 2 = ESI)
//   (SSSSSSSSSS.UUUUUU) IFACE ID#R             remote request
// with the simulated time, not the wall clock, so the log of a lockstep run is as reproducible as its CSV.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "hal/can.h"
#include "hal/clock.h"

namespace cdpr::sim {

// Enough for the longest line: time 19 + space + interface (<= 15) + space + id 8 + "##" + flags + 64 bytes
// in hex 128 + newline + nul = 178.
constexpr std::size_t kCandumpLineCapacity = 192;

// Writes one candump log line (with its newline) for `frame` seen at `time_ns` on `interface_name`.
// Returns the line's length; 0 when `time_ns` is negative or the line would not fit.
std::size_t FormatCandumpLine(const hal::CanFrame& frame, std::int64_t time_ns, const char* interface_name, char* line,
                              std::size_t capacity);

// A hal::Can decorator that appends every frame its node sends or receives, at the clock's time, to a
// candump log. Placed on the coordinator's endpoint above the lockstep layer, it sees every frame on the bus
// (the coordinator's own and every winch's) in the deterministic lockstep order.
class CanLogTap final : public hal::Can {
 public:
  CanLogTap(hal::Can& inner, const hal::Clock& clock) : inner_(inner), clock_(clock) {}
  ~CanLogTap();
  CanLogTap(const CanLogTap&) = delete;
  CanLogTap& operator=(const CanLogTap&) = delete;

  // Starts logging to `path` (truncated). false with the reason in `error` when it cannot be opened.
  bool Open(const std::string& path, const std::string& interface_name, std::string* error);
  // Flushes and closes; false when a write failed (disk full): the log is incomplete, and `error` says so.
  bool Close(std::string* error);
  std::uint64_t frames_logged() const { return frames_logged_; }

 private:
  hal::Status DoSend(const hal::CanFrame& frame) override;
  hal::Status DoReceive(hal::CanFrame& frame) override;
  hal::Status DoPoll(std::int64_t timeout_ns) override { return inner_.Poll(timeout_ns); }
  hal::Status DoSetFilters(const hal::CanFilter* filters, std::size_t count) override {
    return inner_.SetFilters(filters, count);
  }
  hal::CanBusStatus DoGetBusStatus() const override { return inner_.GetBusStatus(); }
  bool DoSupportsFd() const override { return inner_.SupportsFd(); }
  void Log(const hal::CanFrame& frame);

  hal::Can& inner_;
  const hal::Clock& clock_;
  std::FILE* file_ = nullptr;
  std::string interface_name_;
  std::uint64_t frames_logged_ = 0;
  bool write_failed_ = false;
};

}  // namespace cdpr::sim
