// The conformance suite over the UDP multicast bus. Runs only inside a private network namespace with nothing
// but lo (CTest starts it through scripts/run_in_netns.sh); elsewhere every case fails at its first open.
#include "../private_netns.h"
#include "host_benches.h"

namespace cdpr::can_conformance {
namespace {

// Datagrams on lo arrive within microseconds; 100 ms of silence says one is not coming.
constexpr std::int64_t kDeliveryNs = 1'000'000'000;
constexpr std::int64_t kQuietNs = 100'000'000;

std::unique_ptr<CanBench> OpenUdp() {
  const std::string others = bus_test::InterfacesBesidesLoopback();
  if (!others.empty()) {
    ADD_FAILURE() << "refusing to send multicast: this namespace has " << others
                  << "; run through scripts/run_in_netns.sh";
    return nullptr;
  }
  return OpenHostBench("udp:239.74.163.2:43117");
}

const std::vector<Backend>& Backends() {
  static const std::vector<Backend> backends = [] {
    Capabilities udp;
    udp.supports_fd = true;
    return std::vector<Backend>{{"udp", udp, &OpenUdp, kDeliveryNs, kQuietNs}};
  }();
  return backends;
}

}  // namespace

CDPR_CAN_CONFORMANCE(Udp, Backends());

}  // namespace cdpr::can_conformance
