// ScalarMath for __float128 (libquadmath): lets the cable library's templates, the literal transcription
// included, run in 113-bit precision as the reference of the float and double evaluations.
#pragma once

#include <quadmath.h>

#include "cable/scalar_math.h"

namespace cdpr::cable {

template <>
struct ScalarMath<__float128> {
  static __float128 Exp(__float128 x) { return expq(x); }
  static __float128 Log(__float128 x) { return logq(x); }
  static __float128 Log1p(__float128 x) { return log1pq(x); }
  static __float128 Sqrt(__float128 x) { return sqrtq(x); }
  static __float128 Sinh(__float128 x) { return sinhq(x); }
  static __float128 Asinh(__float128 x) { return asinhq(x); }
  static bool IsFinite(__float128 x) { return finiteq(x) != 0; }
};

}  // namespace cdpr::cable

namespace cdpr::cable_reference {

using Quad = __float128;

}  // namespace cdpr::cable_reference
