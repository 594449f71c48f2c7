// Cortex-M4 vector table for mps2-an386: the core exceptions and SysTick. The CMSDK peripheral interrupts
// are not used by any image yet, so every external slot points at the default handler.
#include <cstdint>

#include "board/console.h"
#include "board/exit.h"

extern "C" {
void Reset_Handler();
extern std::uint32_t __stack_top;  // from mps2_an386.ld
}

namespace cdpr::board {
namespace {

// An unexpected exception is a failed image, not a hang until the runner's timeout.
[[noreturn]] void Fatal(const char* what) {
  Flush();
  PutString("board: fatal exception: ");
  PutString(what);
  PutString("\n");
  Exit(kExitFatalException);
}

void NmiHandler() { Fatal("nmi"); }
void HardFaultHandler() { Fatal("hardfault"); }
void MemManageHandler() { Fatal("memmanage"); }
void BusFaultHandler() { Fatal("busfault"); }
void UsageFaultHandler() { Fatal("usagefault"); }
void DefaultHandler() { Fatal("unexpected interrupt"); }

}  // namespace

// SysTick is free-running for timing (systick.h) and its interrupt stays disabled; a weak no-op in case an
// image enables it.
extern "C" __attribute__((weak)) void SysTick_Handler() {}

using Handler = void (*)();

constexpr int kCoreVectors = 16;
constexpr int kExternalVectors = 32;  // mps2-an386 (CMSDK): UARTs, timers, GPIO, ...

struct VectorTable {
  const void* initial_stack;
  Handler entries[kCoreVectors - 1 + kExternalVectors];
};

// The table laid out by hand, several vector slots to a line.
// clang-format off
extern "C" __attribute__((section(".isr_vector"), used)) const VectorTable cdpr_vector_table = {
    &__stack_top,
    {
        Reset_Handler, NmiHandler, HardFaultHandler, MemManageHandler, BusFaultHandler, UsageFaultHandler,
        nullptr, nullptr, nullptr, nullptr,  // reserved
        DefaultHandler,                     // SVCall
        DefaultHandler,                     // DebugMonitor
        nullptr,                             // reserved
        DefaultHandler,                     // PendSV
        SysTick_Handler,
        // External interrupts 0..31.
        DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
        DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
        DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
        DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
        DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler, DefaultHandler,
        DefaultHandler, DefaultHandler,
    },
};
// clang-format on

}  // namespace cdpr::board
