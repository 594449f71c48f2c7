// ARM semihosting (the "bkpt 0xAB" calls QEMU answers when run with -semihosting-config enable=on).
// Without that option a semihosting call locks the core up and QEMU aborts, so an image never runs silently
// without its console.
#pragma once

#include <cstdint>

namespace cdpr::board::semihosting {

enum class Operation : std::uint32_t {
  kWrite0 = 0x04,        // SYS_WRITE0: a NUL-terminated string to the debug console
  kExitExtended = 0x20,  // SYS_EXIT_EXTENDED: stop with a reason and a status
};

// The reason code that, with SYS_EXIT_EXTENDED, makes QEMU exit with exactly the given status.
inline constexpr std::uint32_t kApplicationExit = 0x20026;  // ADP_Stopped_ApplicationExit

std::uint32_t Call(Operation op, const void* argument);

}  // namespace cdpr::board::semihosting
