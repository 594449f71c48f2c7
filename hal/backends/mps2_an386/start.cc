// What the reset handler (startup.S) calls once the FPU is on, .data is copied and .bss is zeroed.
#include "board/exit.h"

extern "C" {
using InitFunction = void (*)();
extern InitFunction __preinit_array_start[], __preinit_array_end[];  // mps2_an386.ld
extern InitFunction __init_array_start[], __init_array_end[];
[[noreturn]] void cdpr_board_start();
}

int main();

extern "C" void cdpr_board_start() {
  for (InitFunction* f = __preinit_array_start; f != __preinit_array_end; ++f) (*f)();
  for (InitFunction* f = __init_array_start; f != __init_array_end; ++f) (*f)();
  cdpr::board::Exit(main());
}
