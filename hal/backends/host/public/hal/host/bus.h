// Host CAN backends behind one interface, chosen at run time by a bus URI "<scheme>:<rest>". The schemes,
// their syntax and what each endpoint sees are the one table BusSchemes() returns (bus.cc); OpenBus, its
// messages, `cdpr_sim --help` and the tests read it. The contract every backend keeps: README.md beside this
// folder's sources. Host only: uses the heap, threads and the OS.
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

// One scheme of the table. `Open` gets the text after "<scheme>:" and sets `error` (without the URI; OpenBus
// adds it) when it returns null.
struct BusScheme {
  using Opener = std::unique_ptr<HostCan> (*)(const std::string& uri, const std::string& rest,
                                              const BusOptions& options, std::string& error);
  const char* name;     // "udp"
  const char* syntax;   // "udp:[<group>[:<port>]]"
  const char* example;  // a URI that opens on a machine set up as docs/simulation.md says
  const char* what;     // one line for --help
  // Endpoints of one URI are in one process only (the simulator then runs the winches as threads).
  bool process_local;
  // Sends datagrams that would leave through a real interface outside a private network namespace.
  bool needs_private_netns;
  // The transport has one endpoint per device (a serial adapter): it cannot be opened once per node, as the
  // simulator does, so OpenBus refuses it and says what to use instead.
  bool single_open;
  Opener open;
};

struct BusSchemeTable {
  const BusScheme* begin() const { return first; }
  const BusScheme* end() const { return first + count; }
  const BusScheme* first;
  std::size_t count;
};

// Every scheme OpenBus knows, in the order --help lists them.
BusSchemeTable BusSchemes();
// The scheme of `uri` ("udp" for "udp:239.74.163.2:43113"), null when the table has none.
const BusScheme* FindBusScheme(const std::string& uri);
// The schemes' names ("inproc, udp, socketcan or slcan") and syntaxes, for messages.
std::string BusSchemeNames();
std::string BusSchemeSyntaxes();
// One line per scheme, "  <syntax>  <what>" padded to a column, for --help.
std::string BusSchemeHelp(const char* indent);

// Opens the bus named by `uri`. On failure returns null and sets `error` to a message that names the bus
// and the reason (bad URI, no such interface, no AF_CAN in this kernel, multicast join refused, ...).
std::unique_ptr<HostCan> OpenBus(const std::string& uri, std::string& error, const BusOptions& options = {});

}  // namespace cdpr::hal::host
