#include "hal/host/bus.h"

#include <algorithm>
#include <array>
#include <cstdlib>

#include "backends.h"
#include "hal/host/system_clock.h"

namespace cdpr::hal::host {

std::int64_t ReceiveTimeNs(const BusOptions& options) {
  static const SteadyClock steady;
  return options.clock != nullptr ? options.clock->NowNs() : steady.NowNs();
}

namespace {

constexpr const char* kDefaultGroup = "239.74.163.2";
constexpr std::uint16_t kDefaultPort = 43113;

bool ParsePort(const std::string& text, std::uint16_t& port) {
  if (text.empty() || text.size() > 5 || text.find_first_not_of("0123456789") != std::string::npos) return false;
  const long v = std::strtol(text.c_str(), nullptr, 10);
  if (v < 1 || v > 65535) return false;
  port = static_cast<std::uint16_t>(v);
  return true;
}

std::unique_ptr<HostCan> OpenInprocScheme(const std::string& uri, const std::string& rest, const BusOptions& options,
                                          std::string&) {
  return OpenInproc(uri, rest, options);
}

std::unique_ptr<HostCan> OpenUdpScheme(const std::string& uri, const std::string& rest, const BusOptions& options,
                                       std::string& error) {
  std::string group = kDefaultGroup;
  std::uint16_t port = kDefaultPort;
  if (!rest.empty()) {
    const std::size_t c = rest.rfind(':');
    group = rest.substr(0, c);
    if (c != std::string::npos && !ParsePort(rest.substr(c + 1), port)) {
      error = "bad port '" + rest.substr(c + 1) + "' (1..65535)";
      return nullptr;
    }
  }
  return OpenUdpMulticast(uri, group, port, options, error);
}

std::unique_ptr<HostCan> OpenSocketCanScheme(const std::string& uri, const std::string& rest, const BusOptions& options,
                                             std::string& error) {
  if (rest.empty()) {
    error = "no interface name (e.g. socketcan:vcan0)";
    return nullptr;
  }
  return OpenSocketCan(uri, rest, options, error);
}

// The simulator opens one endpoint per node on one URI and needs each to see the others' frames; a serial
// adapter (slcan, one tty) has a single endpoint. The kernel's slcan driver turns it into a SocketCAN
// interface that any number of sockets share, which is what the refusal points to.
constexpr std::array<BusScheme, 4> kSchemes{{
    {"inproc", "inproc:[<name>]", "inproc:sim", "in-process: the threads of one process, delivered in send order", true,
     false, false, &OpenInprocScheme},
    {"udp", "udp:[<group>[:<port>]]", "udp:239.74.163.2:43113",
     "UDP multicast on lo, python-can's udp_multicast; default 239.74.163.2:43113", false, true, false, &OpenUdpScheme},
    {"socketcan", "socketcan:<interface>", "socketcan:vcan0", "Linux SocketCAN raw sockets, classic and FD", false,
     false, false, &OpenSocketCanScheme},
    {"slcan", "slcan:<tty>", "slcan:/dev/ttyACM0",
     "refused: a serial adapter is single-open; slcand it, use socketcan:slcan0", false, false, true, nullptr},
}};

// Only the schemes that open, "a, b or c" (the refused ones are not what a user should type).
template <typename Field>
std::string ListOpenable(Field field) {
  std::string list;
  std::size_t n = 0, total = 0;
  for (const BusScheme& s : kSchemes) total += s.open != nullptr ? 1 : 0;
  for (const BusScheme& s : kSchemes) {
    if (s.open == nullptr) continue;
    ++n;
    if (n > 1) list += n == total ? " or " : ", ";
    list += field(s);
  }
  return list;
}

}  // namespace

BusSchemeTable BusSchemes() { return {kSchemes.data(), kSchemes.size()}; }

const BusScheme* FindBusScheme(const std::string& uri) {
  const std::size_t colon = uri.find(':');
  if (colon == std::string::npos) return nullptr;
  const std::string name = uri.substr(0, colon);
  for (const BusScheme& s : kSchemes) {
    if (name == s.name) return &s;
  }
  return nullptr;
}

std::string BusSchemeNames() {
  return ListOpenable([](const BusScheme& s) { return std::string(s.name); });
}

std::string BusSchemeSyntaxes() {
  return ListOpenable([](const BusScheme& s) { return std::string(s.syntax); });
}

std::string BusSchemeHelp(const char* indent) {
  std::size_t width = 0;
  for (const BusScheme& s : kSchemes) width = std::max(width, std::string(s.syntax).size());
  std::string text;
  for (const BusScheme& s : kSchemes) {
    const std::string syntax = s.syntax;
    text += std::string(indent) + syntax + std::string(width - syntax.size() + 2, ' ') + s.what + "\n";
  }
  return text;
}

std::unique_ptr<HostCan> OpenBus(const std::string& uri, std::string& error, const BusOptions& options) {
  const std::size_t colon = uri.find(':');
  const BusScheme* scheme = FindBusScheme(uri);
  std::string why;
  std::unique_ptr<HostCan> bus;
  if (colon == std::string::npos) {
    why = "not a bus URI: expected " + BusSchemeSyntaxes();
  } else if (scheme == nullptr) {
    why = "unknown bus kind '" + uri.substr(0, colon) + "' (" + BusSchemeNames() + ")";
  } else if (scheme->single_open || scheme->open == nullptr) {
    why = std::string("a ") + scheme->name +
          " transport is single-open, and every node (the coordinator and each winch) opens its own endpoint on "
          "the one bus; attach the adapter as a SocketCAN interface (slcand -o -s8 <tty> slcan0, ip link set "
          "up slcan0) and use socketcan:slcan0";
  } else {
    bus = scheme->open(uri, uri.substr(colon + 1), options, why);
  }
  if (!bus) error = "bus '" + uri + "': " + why;
  return bus;
}

}  // namespace cdpr::hal::host
