// The conformance suite over SocketCAN, on the test VM's vcan0 (classic, mtu 16) and vcan1 (CAN FD, mtu 72):
// CTest runs it there (tests/vm, label vm); a missing interface is a failure.
#include "host_benches.h"

namespace cdpr::can_conformance {
namespace {

// vcan's loopback under the VM's TCG: a frame within a second; 100 ms of silence says none is coming.
constexpr std::int64_t kDeliveryNs = 1'000'000'000;
constexpr std::int64_t kQuietNs = 100'000'000;

hal::host::BusOptions Echo() {
  hal::host::BusOptions options;
  options.receive_own = true;
  return options;
}

const std::vector<Backend>& Backends() {
  static const std::vector<Backend> backends = [] {
    Capabilities classic;  // vcan0: mtu 16
    Capabilities echo = classic;
    echo.sees_own_frames = true;
    Capabilities fd;  // vcan1: mtu 72
    fd.supports_fd = true;
    return std::vector<Backend>{
        {"socketcan_vcan0", classic, [] { return OpenHostBench("socketcan:vcan0"); }, kDeliveryNs, kQuietNs},
        {"socketcan_vcan0_receive_own", echo, [] { return OpenHostBench("socketcan:vcan0", Echo()); }, kDeliveryNs,
         kQuietNs},
        {"socketcan_vcan1_fd", fd, [] { return OpenHostBench("socketcan:vcan1"); }, kDeliveryNs, kQuietNs},
    };
  }();
  return backends;
}

}  // namespace

CDPR_CAN_CONFORMANCE(SocketCan, Backends());

}  // namespace cdpr::can_conformance
