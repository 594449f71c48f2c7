#include "board/semihosting.h"

namespace cdpr::board::semihosting {

std::uint32_t Call(Operation op, const void* argument) {
  register std::uint32_t r0 asm("r0") = static_cast<std::uint32_t>(op);
  register const void* r1 asm("r1") = argument;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace cdpr::board::semihosting
