#include "sim/can_log.h"

#include <cerrno>
#include <cinttypes>
#include <cstring>

namespace cdpr::sim {

std::size_t FormatCandumpLine(const hal::CanFrame& frame, std::int64_t time_ns, const char* interface_name, char* line,
                              std::size_t capacity) {
  if (time_ns < 0 || line == nullptr || interface_name == nullptr) return 0;
  const std::int64_t seconds = time_ns / 1'000'000'000;
  const std::int64_t micros = (time_ns % 1'000'000'000) / 1000;
  // candump -l: "(%010lu.%06lu) %s %03X#" for a standard id, "%08X" for an extended one.
  int n = std::snprintf(
      line, capacity,
      frame.extended ? "(%010" PRId64 ".%06" PRId64 ") %s %08" PRIX32 : "(%010" PRId64 ".%06" PRId64 ") %s %03" PRIX32,
      seconds, micros, interface_name, frame.id);
  if (n < 0 || static_cast<std::size_t>(n) >= capacity) return 0;
  std::size_t used = static_cast<std::size_t>(n);
  auto append = [&](const char* format, unsigned value) {
    const int k = std::snprintf(line + used, capacity - used, format, value);
    if (k < 0 || static_cast<std::size_t>(k) >= capacity - used) return false;
    used += static_cast<std::size_t>(k);
    return true;
  };
  bool ok = true;
  if (frame.remote && !frame.fd) {
    ok = append("#R", 0);
  } else if (frame.fd) {
    const unsigned flags = (frame.bitrate_switch ? 1u : 0u) | (frame.error_state_indicator ? 2u : 0u);
    ok = append("##%X", flags);
  } else {
    ok = append("#", 0);
  }
  const std::size_t size = frame.size <= frame.data.size() ? frame.size : frame.data.size();
  for (std::size_t i = 0; ok && !frame.remote && i < size; ++i) ok = append("%02X", frame.data[i]);
  if (!ok || !append("\n", 0)) return 0;
  return used;
}

CanLogTap::~CanLogTap() {
  std::string ignored;
  (void)Close(&ignored);  // a destructor has no one to report to; RunSimulation closes and reports first
}

bool CanLogTap::Open(const std::string& path, const std::string& interface_name, std::string* error) {
  if (interface_name.empty() || interface_name.size() > 15 ||
      interface_name.find_first_of(" ()#\n") != std::string::npos) {
    *error = "CAN log interface name '" + interface_name + "': 1..15 characters, no spaces, '(', ')' or '#'";
    return false;
  }
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    *error = "cannot write the CAN log '" + path + "': " + std::strerror(errno);
    return false;
  }
  interface_name_ = interface_name;
  return true;
}

bool CanLogTap::Close(std::string* error) {
  if (file_ == nullptr) return true;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (write_failed_ || !closed) {
    *error = "the CAN log is incomplete: a write failed after " + std::to_string(frames_logged_) + " frames";
    return false;
  }
  return true;
}

void CanLogTap::Log(const hal::CanFrame& frame) {
  if (file_ == nullptr) return;
  char line[kCandumpLineCapacity];
  const std::size_t n = FormatCandumpLine(frame, clock_.NowNs(), interface_name_.c_str(), line, sizeof line);
  if (n == 0 || std::fwrite(line, 1, n, file_) != n) {
    write_failed_ = true;
    return;
  }
  ++frames_logged_;
}

hal::Status CanLogTap::DoSend(const hal::CanFrame& frame) {
  const hal::Status s = inner_.Send(frame);
  if (s == hal::Status::kOk) Log(frame);  // only what reached the bus
  return s;
}

hal::Status CanLogTap::DoReceive(hal::CanFrame& frame) {
  const hal::Status s = inner_.Receive(frame);
  if (s == hal::Status::kOk) Log(frame);
  return s;
}

}  // namespace cdpr::sim
