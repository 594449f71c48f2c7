#include "winch/slope_tangent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace cdpr::winch {
namespace {

// Distance in units in the last place of the float nearest to `exact`.
double UlpError(float value, double exact) {
  const float nearest = static_cast<float>(exact);
  const double ulp = std::nextafter(std::fabs(nearest), std::numeric_limits<float>::infinity()) - std::fabs(nearest);
  return std::fabs(static_cast<double>(value) - exact) / ulp;
}

TEST(SlopeTangent, WithinThreeUlpOfTheDoubleTangentOverTheSlopeRange) {
  // Every 997th float from 0 to the largest configurable slope, 1.57 rad, and its negative.
  double worst = 0.0;
  float worst_at = 0.0f;
  std::uint32_t bits = 0;
  const float end = 1.57f;
  std::uint32_t end_bits = 0;
  std::memcpy(&end_bits, &end, sizeof end);
  long checked = 0;
  for (bits = 0; bits <= end_bits; bits += 997) {
    float x = 0.0f;
    std::memcpy(&x, &bits, sizeof x);
    for (const float s : {x, -x}) {
      const double error = UlpError(TangentOfSlope(s), std::tan(static_cast<double>(s)));
      if (error > worst) {
        worst = error;
        worst_at = s;
      }
      ASSERT_LE(error, 3.0) << "slope " << s << " tan " << TangentOfSlope(s) << " exact " << std::tan(double(s));
      ++checked;
    }
  }
  EXPECT_GT(checked, 2000000);
  std::printf("TangentOfSlope: worst %.2f ulp at %.9g over %ld slopes\n", worst, worst_at, checked);
}

TEST(SlopeTangent, ExactWhereTheTangentIsSimple) {
  EXPECT_EQ(TangentOfSlope(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(TangentOfSlope(0.78539816f), 1.0f);
  EXPECT_FLOAT_EQ(TangentOfSlope(-0.78539816f), -1.0f);
  // Nearly vertical: 1 / (pi/2 - x) for x = 1.5707f (1.57070005), where the three-part pi/2 matters.
  EXPECT_NEAR(TangentOfSlope(1.5707f), std::tan(static_cast<double>(1.5707f)), 3e-3);
}

}  // namespace
}  // namespace cdpr::winch
