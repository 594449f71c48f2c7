// The board's console formatting and exit path; the CTest test matches the printed lines.
#include <cstdint>

#include "board/console.h"
#include "board/stack_usage.h"

int main() {
  using namespace cdpr::board;
  PutString("unsigned ");
  PutUnsigned(18446744073709551615ull);
  PutString("\nsigned ");
  PutSigned(-9223372036854775807ll - 1);
  PutString("\nratio ");
  PutRatio(12345, 100, 2);
  PutChar(' ');
  PutRatio(2, 3, 3);
  PutString("\nsci ");
  PutScientific(-1.2345678e-5, 8);
  PutChar(' ');
  PutScientific(9.9999999, 3);
  PutChar(' ');
  PutScientific(0.0, 2);
  PutChar(' ');
  PutScientific(6.02214076e23, 9);
  PutString("\nstack ");
  PutUnsigned(StackHighWaterBytes());
  PutString(" of ");
  PutUnsigned(StackReserveBytes());
  PutString("\n");
  return 0;
}
