// Unusable buses are clear errors naming the bus. (UDP buses are opened only in the network-namespace tests
// of tests/bus: joining a group is not done in the host's namespace.)
#include <gtest/gtest.h>

#include "hal/host/bus.h"

namespace cdpr::hal::host {
namespace {

std::string ErrorOf(const std::string& uri) {
  std::string error;
  auto bus = OpenBus(uri, error);
  EXPECT_EQ(bus, nullptr) << uri;
  return error;
}

TEST(OpenBus, BadUrisNameTheBusAndTheProblem) {
  EXPECT_EQ(ErrorOf("vcan0"),
            "bus 'vcan0': not a bus URI: expected socketcan:<interface>, udp:[<group>[:<port>]] or inproc:[<name>]");
  EXPECT_EQ(ErrorOf("can:vcan0"), "bus 'can:vcan0': unknown bus kind 'can' (socketcan, udp or inproc)");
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

TEST(OpenBus, InprocNeedsNoName) {
  std::string error;
  EXPECT_NE(OpenBus("inproc:", error), nullptr) << error;
}

}  // namespace
}  // namespace cdpr::hal::host
