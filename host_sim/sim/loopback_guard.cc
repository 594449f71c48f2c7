#include "sim/loopback_guard.h"

#include <net/if.h>

#include <cstring>

#include "hal/host/bus.h"

namespace cdpr::sim {
namespace {

bool OnlyLoopback(std::string* others) {
  struct if_nameindex* list = if_nameindex();
  if (list == nullptr) return false;
  bool only = true;
  for (struct if_nameindex* i = list; i->if_index != 0; ++i) {
    if (std::strcmp(i->if_name, "lo") != 0) {
      only = false;
      *others += std::string(" ") + i->if_name;
    }
  }
  if_freenameindex(list);
  return only;
}

}  // namespace

std::string RefuseUdpOutsidePrivateNamespace(const std::string& bus_uri, const std::string& how) {
  const hal::host::BusScheme* scheme = hal::host::FindBusScheme(bus_uri);
  if (scheme == nullptr || !scheme->needs_private_netns) return "";
  std::string others;
  if (OnlyLoopback(&others)) return "";
  return "--bus " + bus_uri + ": refusing to send UDP multicast in a network namespace with interfaces besides lo (" +
         others + " ); " + how;
}

}  // namespace cdpr::sim
