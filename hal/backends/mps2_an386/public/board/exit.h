// Ending a firmware image under QEMU: the exit status reaches the host as QEMU's own exit code (semihosting
// SYS_EXIT_EXTENDED), which is how a CTest test passes or fails.
#pragma once

namespace cdpr::board {

// Statuses the board itself uses; an image's main() returns 0 for pass and anything in 1..99 for its own
// failures.
inline constexpr int kExitFatalException = 100;  // a fault or an unexpected interrupt

// Flushes the console and stops the machine with `status` (0..255 reach the host unchanged).
[[noreturn]] void Exit(int status);

}  // namespace cdpr::board
