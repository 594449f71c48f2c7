#include "board/stack_usage.h"

extern "C" {
extern std::uint32_t __stack_limit;  // mps2_an386.ld
extern std::uint32_t __stack_top;
}

namespace cdpr::board {
namespace {

constexpr std::uint32_t kStackPaint = 0xA5A5A5A5;  // written by startup.S

}  // namespace

std::uint32_t StackReserveBytes() {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(&__stack_limit));
}

std::uint32_t StackHighWaterBytes() {
  const volatile std::uint32_t* word = &__stack_limit;
  const volatile std::uint32_t* const top = &__stack_top;
  // Addresses compared as integers: the two linker symbols are different objects to the language.
  while (reinterpret_cast<std::uintptr_t>(word) < reinterpret_cast<std::uintptr_t>(top) && *word == kStackPaint) {
    ++word;
  }
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(top) - reinterpret_cast<std::uintptr_t>(word));
}

}  // namespace cdpr::board
