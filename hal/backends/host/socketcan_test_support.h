// What the SocketCAN tests share: opening an interface, and knowing whether they run in the test VM
// (scripts/vm/run_in_vm.sh sets CDPR_VM_GUEST=1 there). In the VM a missing vcan is a failure, not a skip, and
// only there may a test create, take down or delete interfaces of its own.
#pragma once

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "hal/host/bus.h"

namespace cdpr::hal::host::testing {

inline bool InTestVm() {
  const char* guest = std::getenv("CDPR_VM_GUEST");
  return guest != nullptr && std::string(guest) == "1";
}

inline bool KernelHasCan() {
  const int fd = socket(PF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
  if (fd < 0) return false;
  close(fd);
  return true;
}

// Runs an `ip`/`tc` command in the VM; the test's failure message shows it.
inline int Shell(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

}  // namespace cdpr::hal::host::testing

// Opens `uri` into `bus`; where it cannot be opened, fails in the VM and skips elsewhere (with the reason).
#define CDPR_OPEN_VCAN_OR_SKIP(bus, uri, ...)                                                        \
  do {                                                                                               \
    std::string open_error_;                                                                         \
    bus = ::cdpr::hal::host::OpenBus(uri, open_error_, ##__VA_ARGS__);                               \
    if (!bus && ::cdpr::hal::host::testing::InTestVm()) FAIL() << "in the test VM: " << open_error_; \
    if (!bus) GTEST_SKIP() << "no " << (uri) << " here: " << open_error_;                            \
  } while (false)
