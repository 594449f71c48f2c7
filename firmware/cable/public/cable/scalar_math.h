// The few elementary functions the cable model needs, per scalar type, so the same template compiles to
// single-precision calls on the Cortex-M4F (expf, an inlined vsqrt) and to double or long double on the host.
// A test may specialise ScalarMath for __float128 to evaluate the literal formulas as a reference.
#pragma once

#include <cmath>
#include <limits>

namespace cdpr::cable {

template <typename T>
struct ScalarMath;

template <>
struct ScalarMath<float> {
  static float Exp(float x) { return expf(x); }
  static float Log(float x) { return logf(x); }
  static float Log1p(float x) { return log1pf(x); }
  static float Sqrt(float x) { return __builtin_sqrtf(x); }
  static float Sinh(float x) { return sinhf(x); }
  static float Asinh(float x) { return asinhf(x); }
  static bool IsFinite(float x) { return __builtin_isfinite(x); }
};

template <>
struct ScalarMath<double> {
  static double Exp(double x) { return std::exp(x); }
  static double Log(double x) { return std::log(x); }
  static double Log1p(double x) { return std::log1p(x); }
  static double Sqrt(double x) { return __builtin_sqrt(x); }
  static double Sinh(double x) { return std::sinh(x); }
  static double Asinh(double x) { return std::asinh(x); }
  static bool IsFinite(double x) { return __builtin_isfinite(x); }
};

template <>
struct ScalarMath<long double> {
  static long double Exp(long double x) { return std::exp(x); }
  static long double Log(long double x) { return std::log(x); }
  static long double Log1p(long double x) { return std::log1p(x); }
  static long double Sqrt(long double x) { return std::sqrt(x); }
  static long double Sinh(long double x) { return std::sinh(x); }
  static long double Asinh(long double x) { return std::asinh(x); }
  static bool IsFinite(long double x) { return __builtin_isfinite(x); }
};

}  // namespace cdpr::cable
