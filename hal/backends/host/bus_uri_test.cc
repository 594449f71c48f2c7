// Unusable buses are clear errors naming the bus; the messages list the schemes of the one table. (UDP buses
// are opened only in the network-namespace tests of tests/bus: joining a group is not done in the host's
// namespace.)
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "hal/host/bus.h"

namespace cdpr::hal::host {
namespace {

std::string ErrorOf(const std::string& uri) {
  std::string error;
  auto bus = OpenBus(uri, error);
  EXPECT_EQ(bus, nullptr) << uri;
  return error;
}

// The lists in the messages, joined here from the table's rows: every scheme that opens, in table order.
std::string Joined(bool syntax) {
  std::vector<std::string> parts;
  for (const BusScheme& s : BusSchemes()) {
    if (s.open != nullptr) parts.push_back(syntax ? s.syntax : s.name);
  }
  std::string text;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    text += (i == 0 ? "" : i + 1 == parts.size() ? " or " : ", ") + parts[i];
  }
  return text;
}

TEST(BusSchemes, EachRowIsUniqueItsExampleIsItsOwnAndItsSyntaxIsInTheHelp) {
  std::set<std::string> names;
  const std::string help = BusSchemeHelp("  ");
  for (const BusScheme& s : BusSchemes()) {
    EXPECT_TRUE(names.insert(s.name).second) << s.name;
    EXPECT_EQ(std::string(s.syntax).rfind(std::string(s.name) + ":", 0), 0u) << s.syntax;
    EXPECT_EQ(FindBusScheme(s.example), &s) << s.example;
    EXPECT_NE(help.find(std::string("  ") + s.syntax + "  "), std::string::npos) << help;
    EXPECT_NE(help.find(s.what), std::string::npos) << help;
    // A scheme opens, or is single-open and refused: never neither.
    EXPECT_EQ(s.open == nullptr, s.single_open) << s.name;
  }
  EXPECT_EQ(FindBusScheme("vcan0"), nullptr);
  EXPECT_EQ(FindBusScheme("can:vcan0"), nullptr);
}

TEST(OpenBus, BadUrisNameTheBusAndTheProblem) {
  EXPECT_EQ(BusSchemeSyntaxes(), Joined(true));
  EXPECT_EQ(BusSchemeNames(), Joined(false));
  EXPECT_EQ(ErrorOf("vcan0"), "bus 'vcan0': not a bus URI: expected " + Joined(true));
  EXPECT_EQ(ErrorOf("can:vcan0"), "bus 'can:vcan0': unknown bus kind 'can' (" + Joined(false) + ")");
  EXPECT_EQ(ErrorOf("socketcan:"), "bus 'socketcan:': no interface name (e.g. socketcan:vcan0)");
  EXPECT_EQ(ErrorOf("udp:239.74.163.2:99999"), "bus 'udp:239.74.163.2:99999': bad port '99999' (1..65535)");
  EXPECT_EQ(ErrorOf("udp:10.0.0.1:43113"), "bus 'udp:10.0.0.1:43113': 10.0.0.1 is not a multicast group (224.0.0.0/4)");
  EXPECT_EQ(ErrorOf("udp:bus.example:43113"), "bus 'udp:bus.example:43113': 'bus.example' is not an IPv4 address");
}

// The port's range and the group's at their edges, with groups that are refused before any socket is opened
// (a port in range then reaches the group check, a port out of range never does).
TEST(OpenBus, PortAndGroupRangesAtTheirEdges) {
  EXPECT_EQ(ErrorOf("udp:10.0.0.1:0"), "bus 'udp:10.0.0.1:0': bad port '0' (1..65535)");
  EXPECT_EQ(ErrorOf("udp:10.0.0.1:1"), "bus 'udp:10.0.0.1:1': 10.0.0.1 is not a multicast group (224.0.0.0/4)");
  EXPECT_EQ(ErrorOf("udp:10.0.0.1:65535"), "bus 'udp:10.0.0.1:65535': 10.0.0.1 is not a multicast group (224.0.0.0/4)");
  EXPECT_EQ(ErrorOf("udp:10.0.0.1:65536"), "bus 'udp:10.0.0.1:65536': bad port '65536' (1..65535)");
  EXPECT_EQ(ErrorOf("udp:223.255.255.255:43113"),
            "bus 'udp:223.255.255.255:43113': 223.255.255.255 is not a multicast group (224.0.0.0/4)");
  EXPECT_EQ(ErrorOf("udp:240.0.0.0:43113"),
            "bus 'udp:240.0.0.0:43113': 240.0.0.0 is not a multicast group (224.0.0.0/4)");
}

TEST(OpenBus, MissingSocketCanInterfaceIsNamed) {
  const std::string error = ErrorOf("socketcan:nosuchcan7");
  EXPECT_EQ(error.rfind("bus 'socketcan:nosuchcan7': ", 0), 0u) << error;
  // Either this kernel has no AF_CAN at all, or the interface does not exist: both are said.
  EXPECT_TRUE(error.find("no SocketCAN") != std::string::npos ||
              error.find("no such CAN interface 'nosuchcan7'") != std::string::npos)
      << error;
}

// A transport with one endpoint per device cannot carry the simulator's one endpoint per node: refused before
// the device is touched, with the way to share it.
TEST(OpenBus, SingleOpenTransportsAreRefusedWithTheWayAround) {
  EXPECT_EQ(ErrorOf("slcan:/dev/ttyACM0"),
            "bus 'slcan:/dev/ttyACM0': a slcan transport is single-open, and every node (the coordinator and each "
            "winch) opens its own endpoint on the one bus; attach the adapter as a SocketCAN interface (slcand -o "
            "-s8 <tty> slcan0, ip link set up slcan0) and use socketcan:slcan0");
  for (const BusScheme& s : BusSchemes()) {
    if (s.single_open) {
      EXPECT_NE(ErrorOf(s.example).find("single-open"), std::string::npos) << s.name;
    }
  }
}

TEST(OpenBus, InprocNeedsNoName) {
  std::string error;
  EXPECT_NE(OpenBus("inproc:", error), nullptr) << error;
}

}  // namespace
}  // namespace cdpr::hal::host
