// tan of the measured slope angle, for the forward model (which takes the slope as dz/dx). newlib's tanf
// costs about 60 instructions on the M4 for a general argument; the slope is always inside (-pi/2, pi/2)
// (hal::SlopeReading), where one reduction by pi/2 and Cephes' minimax polynomial on [-pi/4, pi/4] (S. L.
// Moshier, Cephes Math Library, tanf.c: relative error 1.7e-8) need about 20. slope_tangent_test checks it
// against the double tan of every 997th float of the slope range: within 3 ulp (newlib's: 1), i.e.
// 2e-7 relative, far below any slope sensor's resolution.
#pragma once

namespace cdpr::winch {

// |slope_rad| < pi/2; outside, the result is the tangent of the angle reduced by pi/2 once (meaningless).
inline float TangentOfSlope(float slope_rad) {
  const float x = slope_rad < 0.0f ? -slope_rad : slope_rad;
  const bool reduce = x >= 0.785398163f;  // pi/4, the end of the polynomial's interval
  // z = x - pi/2 in three parts (Cody-Waite): the first two subtractions are exact, so z keeps its
  // relative precision next to pi/2, where tan is -1/z.
  const float z =
      reduce ? ((x - 2.0f * 0.78515625f) - 2.0f * 2.4187564849853515625e-4f) - 2.0f * 3.77489497744594108e-8f : x;
  const float zz = z * z;
  const float p =
      (((((9.38540185543e-3f * zz + 3.11992232697e-3f) * zz + 2.44301354525e-2f) * zz + 5.34112807005e-2f) * zz +
        1.33387994085e-1f) *
           zz +
       3.33331568548e-1f) *
          zz * z +
      z;
  const float t = reduce ? -1.0f / p : p;
  return slope_rad < 0.0f ? -t : t;
}

}  // namespace cdpr::winch
