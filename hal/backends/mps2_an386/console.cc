#include "board/console.h"

#include "board/semihosting.h"

namespace cdpr::board {
namespace {

// One semihosting call per line: each call is a trap to the host, far slower than buffering.
constexpr int kLineCapacity = 160;
char line[kLineCapacity + 1];
int line_length = 0;

}  // namespace

void Flush() {
  if (line_length == 0) return;
  line[line_length] = '\0';
  semihosting::Call(semihosting::Operation::kWrite0, line);
  line_length = 0;
}

void PutChar(char c) {
  line[line_length++] = c;
  if (c == '\n' || line_length == kLineCapacity) Flush();
}

void PutString(const char* text) {
  while (*text != '\0') PutChar(*text++);
}

void PutUnsigned(std::uint64_t value) {
  char digits[20];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value != 0);
  while (n > 0) PutChar(digits[--n]);
}

void PutSigned(std::int64_t value) {
  if (value < 0) {
    PutChar('-');
    // Negate in unsigned arithmetic so INT64_MIN does not overflow.
    PutUnsigned(~static_cast<std::uint64_t>(value) + 1);
  } else {
    PutUnsigned(static_cast<std::uint64_t>(value));
  }
}

void PutRatio(std::uint64_t value, std::uint64_t divisor, int decimals) {
  std::uint64_t scale = 1;
  for (int i = 0; i < decimals; ++i) scale *= 10;
  const std::uint64_t scaled = (value * scale + divisor / 2) / divisor;
  PutUnsigned(scaled / scale);
  if (decimals <= 0) return;
  PutChar('.');
  std::uint64_t fraction = scaled % scale;
  for (std::uint64_t place = scale / 10; place > 0; place /= 10) {
    PutChar(static_cast<char>('0' + fraction / place));
    fraction %= place;
  }
}

void PutScientific(double value, int significant_digits) {
  if (value != value) {
    PutString("nan");
    return;
  }
  if (value < 0) {
    PutChar('-');
    value = -value;
  }
  if (value > 1.7976931348623157e308) {
    PutString("inf");
    return;
  }
  if (significant_digits < 1) significant_digits = 1;
  if (significant_digits > 17) significant_digits = 17;
  int exponent = 0;
  if (value != 0.0) {
    // Scaling by powers of ten in double costs a few ulp, far below the digits printed.
    while (value >= 1e16) {
      value *= 1e-16;
      exponent += 16;
    }
    while (value >= 10.0) {
      value *= 0.1;
      ++exponent;
    }
    while (value < 1e-16) {
      value *= 1e16;
      exponent -= 16;
    }
    while (value < 1.0) {
      value *= 10.0;
      --exponent;
    }
  }
  std::uint64_t limit = 1;  // 10^significant_digits
  for (int i = 0; i < significant_digits; ++i) limit *= 10;
  std::uint64_t mantissa = static_cast<std::uint64_t>(value * static_cast<double>(limit / 10) + 0.5);
  if (mantissa >= limit) {  // rounding carried into a new digit (9.99.. -> 10.0)
    mantissa /= 10;
    ++exponent;
  }
  char digits[17];
  for (int i = significant_digits - 1; i >= 0; --i) {
    digits[i] = static_cast<char>('0' + mantissa % 10);
    mantissa /= 10;
  }
  PutChar(digits[0]);
  if (significant_digits > 1) {
    PutChar('.');
    for (int i = 1; i < significant_digits; ++i) PutChar(digits[i]);
  }
  PutChar('e');
  PutChar(exponent < 0 ? '-' : '+');
  const int magnitude = exponent < 0 ? -exponent : exponent;
  if (magnitude < 10) PutChar('0');
  PutUnsigned(static_cast<std::uint64_t>(magnitude));
}

}  // namespace cdpr::board
