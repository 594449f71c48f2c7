// The bad-input checks of the on-target vectors tests: a status that is not the expected one is counted
// and printed with what was being checked.
#pragma once

#include "board/console.h"
#include "cable/status.h"

namespace cdpr::target_tests {

inline void ExpectStatus(const char* what, cable::Status got, cable::Status expected, int* failures) {
  if (got == expected) return;
  ++*failures;
  board::PutString("FAIL ");
  board::PutString(what);
  board::PutString(": got ");
  board::PutString(cable::Name(got));
  board::PutString(", expected ");
  board::PutString(cable::Name(expected));
  board::PutString("\n");
}

}  // namespace cdpr::target_tests
