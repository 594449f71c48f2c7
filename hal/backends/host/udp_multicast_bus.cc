// UDP multicast bus, wire-compatible with python-can's udp_multicast interface (IPv4). Host-only: the group
// is joined on, and sent to through, the loopback interface 127.0.0.1, never the default route.
// Two sockets: one bound to the group's port (SO_REUSEADDR, as python-can requires of its peers) receives;
// one on an ephemeral port sends, so that our own datagrams are recognised by their source port.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <deque>
#include <vector>

#include "backends.h"
#include "hal/host/python_can_wire.h"

namespace cdpr::hal::host {
namespace {

constexpr int kReceiveBufferBytes = 4 << 20;  // 4 MiB: no loss at 238k frames/s (platform-facts)

std::string Errno(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

class UdpMulticastBus final : public HostCan {
 public:
  UdpMulticastBus(const std::string& uri, const BusOptions& options) : HostCan(uri), options_(options) {
    status_.state = CanBusState::kErrorActive;
  }
  ~UdpMulticastBus() override {
    if (rx_ >= 0) close(rx_);
    if (tx_ >= 0) close(tx_);
  }

  bool Open(const std::string& group, std::uint16_t port, std::string& error) {
    if (inet_pton(AF_INET, group.c_str(), &group_.sin_addr) != 1) {
      error = "'" + group + "' is not an IPv4 address";
      return false;
    }
    if ((ntohl(group_.sin_addr.s_addr) >> 28) != 0xE) {
      error = group + " is not a multicast group (224.0.0.0/4)";
      return false;
    }
    group_.sin_family = AF_INET;
    group_.sin_port = htons(port);
    in_addr loopback{};
    loopback.s_addr = htonl(INADDR_LOOPBACK);

    rx_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (rx_ < 0) return (error = Errno("socket")), false;
    const int one = 1;
    if (setsockopt(rx_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0) return (error = Errno("SO_REUSEADDR")), false;
    // SO_RCVBUF is capped by net.core.rmem_max; SO_RCVBUFFORCE (root, also in a user namespace we own) is not.
    if (setsockopt(rx_, SOL_SOCKET, SO_RCVBUFFORCE, &kReceiveBufferBytes, sizeof kReceiveBufferBytes) != 0) {
      setsockopt(rx_, SOL_SOCKET, SO_RCVBUF, &kReceiveBufferBytes, sizeof kReceiveBufferBytes);
    }
    sockaddr_in bind_addr{};
    bind_addr.sin_family = AF_INET;
    bind_addr.sin_port = htons(port);
    bind_addr.sin_addr.s_addr = htonl(INADDR_ANY);
    if (bind(rx_, reinterpret_cast<sockaddr*>(&bind_addr), sizeof bind_addr) != 0) {
      return (error = Errno("bind to the group's port")), false;
    }
    ip_mreq request{};
    request.imr_multiaddr = group_.sin_addr;
    request.imr_interface = loopback;
    if (setsockopt(rx_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &request, sizeof request) != 0) {
      return (error = Errno("joining the group on 127.0.0.1 (IP_ADD_MEMBERSHIP)")), false;
    }

    tx_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (tx_ < 0) return (error = Errno("socket")), false;
    if (setsockopt(tx_, IPPROTO_IP, IP_MULTICAST_IF, &loopback, sizeof loopback) != 0) {
      return (error = Errno("IP_MULTICAST_IF 127.0.0.1")), false;
    }
    const unsigned char ttl = 1;
    const unsigned char loop = 1;
    setsockopt(tx_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl);
    setsockopt(tx_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop);
    sockaddr_in local{};
    local.sin_family = AF_INET;
    local.sin_addr = loopback;
    if (bind(tx_, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) return (error = Errno("bind")), false;
    socklen_t len = sizeof local;
    getsockname(tx_, reinterpret_cast<sockaddr*>(&local), &len);
    own_port_ = local.sin_port;
    return true;
  }

  int fd() const override { return rx_; }
  std::size_t malformed_count() const override { return malformed_; }

 private:
  Status DoSend(const CanFrame& frame) override {
    std::uint8_t datagram[kMaxPythonCanDatagram];
    const std::int64_t now_ns = ReceiveTimeNs(options_);
    const std::size_t size = EncodePythonCan(frame, static_cast<double>(now_ns) * 1e-9, datagram);
    const ssize_t sent = sendto(tx_, datagram, size, 0, reinterpret_cast<const sockaddr*>(&group_), sizeof group_);
    if (sent != static_cast<ssize_t>(size)) {
      ++status_.tx_dropped_count;
      return errno == EAGAIN || errno == ENOBUFS ? Status::kResourceExhausted : Status::kInternal;
    }
    ++status_.tx_frame_count;
    return Status::kOk;
  }

  // Moves every pending datagram into the queue (decoded, own frames and filtered ones dropped).
  void Drain() {
    std::uint8_t buffer[2048];
    for (;;) {
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t n = recvfrom(rx_, buffer, sizeof buffer, 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n < 0) return;  // EAGAIN: nothing more
      if (!options_.receive_own && from.sin_port == own_port_ && from.sin_addr.s_addr == htonl(INADDR_LOOPBACK)) {
        continue;
      }
      CanFrame frame;
      double timestamp_s = 0.0;
      if (!DecodePythonCan(buffer, static_cast<std::size_t>(n), frame, timestamp_s)) {
        ++malformed_;
        continue;
      }
      if (!FilterAccepts(filters_.data(), filters_.size(), frame)) continue;
      if (queue_.size() >= options_.receive_queue_capacity) {
        queue_.pop_front();
        ++status_.rx_overflow_count;
      }
      frame.timestamp_ns = ReceiveTimeNs(options_);
      queue_.push_back(frame);
    }
  }

  Status DoReceive(CanFrame& frame) override {
    if (queue_.empty()) Drain();
    if (queue_.empty()) return Status::kUnavailable;
    frame = queue_.front();
    queue_.pop_front();
    ++status_.rx_frame_count;
    return Status::kOk;
  }

  Status DoPoll(std::int64_t timeout_ns) override {
    if (!queue_.empty()) return Status::kOk;
    timespec deadline{};
    clock_gettime(CLOCK_MONOTONIC, &deadline);
    const std::int64_t end = std::int64_t{deadline.tv_sec} * 1000000000 + deadline.tv_nsec + timeout_ns;
    for (;;) {
      Drain();
      if (!queue_.empty()) return Status::kOk;
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const std::int64_t left = end - (std::int64_t{now.tv_sec} * 1000000000 + now.tv_nsec);
      if (left <= 0) return Status::kDeadlineExceeded;
      pollfd p{rx_, POLLIN, 0};
      timespec wait{static_cast<time_t>(left / 1000000000), static_cast<long>(left % 1000000000)};
      ppoll(&p, 1, &wait, nullptr);
    }
  }

  Status DoSetFilters(const CanFilter* filters, std::size_t count) override {
    filters_.assign(filters, filters + count);
    return Status::kOk;
  }
  CanBusStatus DoGetBusStatus() const override { return status_; }
  bool DoSupportsFd() const override { return true; }

  BusOptions options_;
  int rx_ = -1;
  int tx_ = -1;
  sockaddr_in group_{};
  in_port_t own_port_ = 0;
  std::deque<CanFrame> queue_;
  std::vector<CanFilter> filters_;
  CanBusStatus status_;
  std::size_t malformed_ = 0;
};

}  // namespace

std::unique_ptr<HostCan> OpenUdpMulticast(const std::string& uri, const std::string& group, std::uint16_t port,
                                          const BusOptions& options, std::string& error) {
  auto bus = std::make_unique<UdpMulticastBus>(uri, options);
  if (!bus->Open(group, port, error)) return nullptr;
  return bus;
}

}  // namespace cdpr::hal::host
