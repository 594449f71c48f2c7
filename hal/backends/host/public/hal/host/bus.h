// Host CAN backends behind one interface, chosen at run time by a bus URI:
//   socketcan:<ifname>        Linux SocketCAN raw socket (classic and FD), e.g. socketcan:vcan0
//   udp:[<group>[:<port>]]    UDP multicast, wire-compatible with python-can's udp_multicast interface;
//                             default udp:239.74.163.2:43113, host-only (joined and sent on 127.0.0.1)
//   inproc:[<name>]           in-process bus (threads of one process), deterministic delivery order
// Host only: uses the heap, threads and the OS.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "hal/can.h"
#include "hal/clock.h"

namespace cdpr::hal::host {

struct BusOptions {
  // Receive timestamps come from this clock (the simulator's, for byte-identical logs); null: CLOCK_MONOTONIC.
  const Clock* clock = nullptr;
  // Deliver the frames this endpoint sent back to it (python-can's udp_multicast does; SocketCAN does not).
  bool receive_own = false;
  // Frames buffered per endpoint before the oldest are dropped and counted (inproc, udp).
  std::size_t receive_queue_capacity = 65536;
};

// A host bus: a hal::Can that knows its URI and can be waited on from a poll() loop.
class HostCan : public Can {
 public:
  // Host buses are owned through unique_ptr<HostCan> (OpenBus); hal::Can itself is never deleted.
  virtual ~HostCan() = default;

  const std::string& uri() const { return uri_; }
  // A file descriptor that is readable when Poll would return kOk (-1 when there is none).
  virtual int fd() const = 0;
  // Datagrams or frames that arrived but were not CAN frames of this bus (bad msgpack, bad id...).
  virtual std::size_t malformed_count() const { return 0; }

 protected:
  explicit HostCan(std::string uri) : uri_(std::move(uri)) {}

 private:
  std::string uri_;
};

// Opens the bus named by `uri`. On failure returns null and sets `error` to a message that names the bus
// and the reason (bad URI, no such interface, no AF_CAN in this kernel, multicast join refused, ...).
std::unique_ptr<HostCan> OpenBus(const std::string& uri, std::string& error, const BusOptions& options = {});

}  // namespace cdpr::hal::host
