// Guard of every test that sends UDP multicast: it must run in a network namespace whose only interface is
// lo (scripts/run_in_netns.sh sets that up), never in the host's, where multicast would leave through eth0.
#pragma once

#include <net/if.h>

#include <string>

namespace cdpr::bus_test {

// Empty when the only interface is lo; otherwise the names of the others.
inline std::string InterfacesBesidesLoopback() {
  std::string others;
  struct if_nameindex* list = if_nameindex();
  if (list == nullptr) return "(cannot list interfaces)";
  for (struct if_nameindex* i = list; i->if_index != 0; ++i) {
    if (std::string(i->if_name) != "lo") others += std::string(others.empty() ? "" : " ") + i->if_name;
  }
  if_freenameindex(list);
  return others;
}

}  // namespace cdpr::bus_test
