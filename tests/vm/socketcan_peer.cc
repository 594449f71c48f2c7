// The project's side of the can-utils interop test (tests/vm/can_utils_interop.sh): frames in can-utils'
// compact text (cansend's input, candump -L's output: 123#DEADBEEF, 1ABCDE42#00, 321#R4, 1F0##1AABB...),
//   socketcan_peer send <uri> <frame>...             send each frame through hal::host::OpenBus
//   socketcan_peer receive <uri> <count> <timeout_ms> print "ready", then each frame received, in that text
// Exit 1 with a message naming the bad frame, the failed call or the missing frames.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "hal/host/bus.h"

namespace {

using cdpr::hal::CanFrame;
using cdpr::hal::Status;

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool ParseHex(const std::string& text, std::uint32_t& value) {
  if (text.empty() || text.size() > 8) return false;
  value = 0;
  for (char c : text) {
    if (HexDigit(c) < 0) return false;
    value = value * 16 + static_cast<std::uint32_t>(HexDigit(c));
  }
  return true;
}

// can-utils' lib.c conventions: 3 hex digits a standard id, 8 an extended one; "##<flags>" an FD frame.
bool ParseFrame(const std::string& text, CanFrame& f) {
  f = CanFrame{};
  const std::size_t hash = text.find('#');
  if (hash != 3 && hash != 8) return false;
  f.extended = hash == 8;
  if (!ParseHex(text.substr(0, hash), f.id)) return false;
  std::string rest = text.substr(hash + 1);
  if (!rest.empty() && rest[0] == 'R') {
    f.remote = true;
    std::uint32_t dlc = 0;
    if (rest.size() > 2 || (rest.size() == 2 && (!ParseHex(rest.substr(1), dlc) || dlc > 8))) return false;
    f.size = static_cast<std::uint8_t>(dlc);
    return true;
  }
  if (!rest.empty() && rest[0] == '#') {
    const int flags = rest.size() > 1 ? HexDigit(rest[1]) : -1;
    if (flags < 0 || flags > 3) return false;
    f.fd = true;
    f.bitrate_switch = (flags & 1) != 0;
    f.error_state_indicator = (flags & 2) != 0;
    rest = rest.substr(2);
  }
  if (rest.size() % 2 != 0 || rest.size() / 2 > f.data.size()) return false;
  for (std::size_t i = 0; i < rest.size(); i += 2) {
    const int hi = HexDigit(rest[i]);
    const int lo = HexDigit(rest[i + 1]);
    if (hi < 0 || lo < 0) return false;
    f.data[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  f.size = static_cast<std::uint8_t>(rest.size() / 2);
  return IsWellFormed(f);
}

std::string FormatFrame(const CanFrame& f) {
  char buf[200];
  int n = std::snprintf(buf, sizeof buf, f.extended ? "%08X#" : "%03X#", static_cast<unsigned>(f.id));
  if (f.remote) {
    if (f.size > 0) n += std::snprintf(buf + n, sizeof buf - n, "R%u", f.size);
    else n += std::snprintf(buf + n, sizeof buf - n, "R");
    return std::string(buf, static_cast<std::size_t>(n));
  }
  if (f.fd) {
    n += std::snprintf(buf + n, sizeof buf - n, "#%X",
                       (f.bitrate_switch ? 1u : 0u) | (f.error_state_indicator ? 2u : 0u));
  }
  for (int i = 0; i < f.size; ++i) n += std::snprintf(buf + n, sizeof buf - n, "%02X", f.data[i]);
  return std::string(buf, static_cast<std::size_t>(n));
}

std::unique_ptr<cdpr::hal::host::HostCan> Open(const char* uri) {
  std::string error;
  auto bus = cdpr::hal::host::OpenBus(uri, error);
  if (!bus) std::fprintf(stderr, "socketcan_peer: %s\n", error.c_str());
  return bus;
}

int Send(const char* uri, int count, char** frames) {
  auto bus = Open(uri);
  if (!bus) return 1;
  for (int i = 0; i < count; ++i) {
    CanFrame f;
    if (!ParseFrame(frames[i], f)) {
      std::fprintf(stderr, "socketcan_peer: '%s' is not a frame in can-utils' text\n", frames[i]);
      return 1;
    }
    const Status s = bus->Send(f);
    if (s != Status::kOk) {
      std::fprintf(stderr, "socketcan_peer: sending %s: %s\n", frames[i], cdpr::hal::Name(s));
      return 1;
    }
  }
  return 0;
}

int Receive(const char* uri, long count, long timeout_ms) {
  auto bus = Open(uri);
  if (!bus) return 1;
  std::printf("ready\n");
  std::fflush(stdout);
  long received = 0;
  while (received < count) {
    if (bus->Poll(timeout_ms * 1'000'000) != Status::kOk) {
      std::fprintf(stderr, "socketcan_peer: %ld of %ld frames within %ld ms\n", received, count, timeout_ms);
      return 1;
    }
    CanFrame f;
    Status s;
    while (received < count && (s = bus->Receive(f)) == Status::kOk) {
      std::printf("%s\n", FormatFrame(f).c_str());
      ++received;
    }
    if (received < count && s != Status::kUnavailable) {
      std::fprintf(stderr, "socketcan_peer: receive: %s\n", cdpr::hal::Name(s));
      return 1;
    }
  }
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "send" && argc >= 3) return Send(argv[2], argc - 3, argv + 3);
  if (mode == "receive" && argc == 5) {
    char* end = nullptr;
    const long count = std::strtol(argv[3], &end, 10);
    const long timeout_ms = std::strtol(argv[4], nullptr, 10);
    if (*end == '\0' && count > 0 && timeout_ms > 0) return Receive(argv[2], count, timeout_ms);
  }
  std::fprintf(stderr, "usage: socketcan_peer send <uri> <frame>... | receive <uri> <count> <timeout_ms>\n");
  return 2;
}
