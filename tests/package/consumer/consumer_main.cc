// Exit 0 when the installed model and codec give the hand-derived answers.
#include <cmath>
#include <cstdio>

#include "consumer.h"

int main() {
  // A level cable of span 20 m, w = 1 N/m, EA0 = 1e6 N, tbx = 1000 N. (31) is the series of
  // L0 = integral over the catenary x in [-10, 10] of cosh(w x / H) / (1 + H cosh(w x / H) / EA0) dx, which
  // is 19.98035265 m (mpmath quadrature, 30 digits): 20.00033334 m of arc (2 H / w) sinh(w xb / (2 H)),
  // less 0.02000067 m of stretch, plus 2e-5 m from the R^2 term. The order-3 series in float is within
  // 1e-5 m of it (its remainder is ~1e-8 m; float's step at 20 m is 2e-6 m).
  float length_m = 0.0f;
  if (!UnstrainedLengthOfLevelCable(1000.0f, &length_m) || std::fabs(length_m - 19.9803526f) > 1e-5f) {
    std::printf("consumer: L0 = %.6f m, expected 19.980353 m\n", static_cast<double>(length_m));
    return 1;
  }
  unsigned char byte = 0;
  unsigned id = 0;
  if (!EncodeSync(42, &byte, &id) || byte != 42 || id != 0x080) {
    std::printf("consumer: Sync frame id 0x%03x byte %u, expected 0x080 and 42\n", id, byte);
    return 1;
  }
  std::printf("consumer: L0 = %.6f m, Sync 0x%03x [%u]: as expected\n", static_cast<double>(length_m), id, byte);
  return 0;
}
