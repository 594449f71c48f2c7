#include "board/systick.h"

namespace cdpr::board::systick {
namespace {

// ARMv7-M System Timer registers (ARM DDI 0403, B3.3).
struct Registers {
  volatile std::uint32_t csr;  // control and status
  volatile std::uint32_t rvr;  // reload value
  volatile std::uint32_t cvr;  // current value
  volatile std::uint32_t calib;
};
constexpr std::uintptr_t kBase = 0xE000E010;
constexpr std::uint32_t kEnable = 1u << 0;
constexpr std::uint32_t kProcessorClock = 1u << 2;

Registers& Timer() { return *reinterpret_cast<Registers*>(kBase); }

}  // namespace

void Start() {
  Timer().csr = 0;
  Timer().rvr = kMask;
  Timer().cvr = 0;  // any write clears the counter; it reloads from rvr on the next tick
  Timer().csr = kEnable | kProcessorClock;
}

std::uint32_t Now() { return Timer().cvr & kMask; }

}  // namespace cdpr::board::systick
