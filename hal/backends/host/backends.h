// The constructors of the host backends, for OpenBus (bus.cc). Each returns null and sets `error` (without
// the URI prefix; OpenBus adds it) when the bus cannot be opened.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "hal/host/bus.h"

namespace cdpr::hal::host {

std::unique_ptr<HostCan> OpenInproc(const std::string& uri, const std::string& name, const BusOptions& options);
std::unique_ptr<HostCan> OpenUdpMulticast(const std::string& uri, const std::string& group, std::uint16_t port,
                                          const BusOptions& options, std::string& error);
std::unique_ptr<HostCan> OpenSocketCan(const std::string& uri, const std::string& interface_name,
                                       const BusOptions& options, std::string& error);

// Receive timestamp on the options' clock, or CLOCK_MONOTONIC.
std::int64_t ReceiveTimeNs(const BusOptions& options);

}  // namespace cdpr::hal::host
