#include "hal/host/bus.h"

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

}  // namespace

std::unique_ptr<HostCan> OpenBus(const std::string& uri, std::string& error, const BusOptions& options) {
  const std::size_t colon = uri.find(':');
  const std::string scheme = colon == std::string::npos ? uri : uri.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : uri.substr(colon + 1);
  std::string why;
  std::unique_ptr<HostCan> bus;
  if (colon == std::string::npos) {
    why = "not a bus URI: expected socketcan:<interface>, udp:[<group>[:<port>]] or inproc:[<name>]";
  } else if (scheme == "inproc") {
    bus = OpenInproc(uri, rest, options);
  } else if (scheme == "socketcan") {
    if (rest.empty()) {
      why = "no interface name (e.g. socketcan:vcan0)";
    } else {
      bus = OpenSocketCan(uri, rest, options, why);
    }
  } else if (scheme == "udp") {
    std::string group = kDefaultGroup;
    std::uint16_t port = kDefaultPort;
    if (!rest.empty()) {
      const std::size_t c = rest.rfind(':');
      group = rest.substr(0, c);
      if (c != std::string::npos && !ParsePort(rest.substr(c + 1), port)) {
        why = "bad port '" + rest.substr(c + 1) + "' (1..65535)";
      }
    }
    if (why.empty()) bus = OpenUdpMulticast(uri, group, port, options, why);
  } else {
    why = "unknown bus kind '" + scheme + "' (socketcan, udp or inproc)";
  }
  if (!bus) error = "bus '" + uri + "': " + why;
  return bus;
}

}  // namespace cdpr::hal::host
