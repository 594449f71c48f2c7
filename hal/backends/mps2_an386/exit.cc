#include "board/exit.h"

#include <cstdint>

#include "board/console.h"
#include "board/semihosting.h"

namespace cdpr::board {

void Exit(int status) {
  Flush();
  const std::uint32_t block[2] = {semihosting::kApplicationExit, static_cast<std::uint32_t>(status)};
  semihosting::Call(semihosting::Operation::kExitExtended, block);
  for (;;) {
    // Only reached if the debugger ignored the exit request.
  }
}

}  // namespace cdpr::board
