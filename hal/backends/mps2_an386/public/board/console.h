// Heap-free text output over semihosting, buffered by line. No printf: newlib-nano's formatted output of
// floating-point numbers allocates, and the images must link without a heap.
#pragma once

#include <cstdint>

namespace cdpr::board {

void PutString(const char* text);
void PutChar(char c);
void PutUnsigned(std::uint64_t value);
void PutSigned(std::int64_t value);
// value / divisor with `decimals` digits after the point, rounded to nearest (e.g. 12345 / 100 -> "123.45").
void PutRatio(std::uint64_t value, std::uint64_t divisor, int decimals);
// Scientific notation with `significant_digits` (1..17) digits, e.g. "-1.234567e-05"; "nan", "inf" as such.
// Formatting is done in double (software floating point on the M4): for reports, not for hot loops.
void PutScientific(double value, int significant_digits);
// Sends what is buffered (a newline does so too).
void Flush();

}  // namespace cdpr::board
