// The rest check of a held platform: block means of the fed-back horizontal tensions, compared block to block.
#include "coordinator/rest_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cdpr::coordinator {
namespace {

constexpr std::int64_t kExchangeNs = 4'000'000;

// Feeds `blocks` blocks of 2 winches at the exchange rate, 63 readings each (0..248 ms of a 250 ms block; the
// first reading of the next closes it); winch 1's horizontal tension is `tension_n(block, reading)` (slope 0),
// winch 2's 500 N. Returns how many blocks were complete when rest was first reported (0: never).
template <typename Tension>
int BlocksToRest(RestCheck& check, int blocks, Tension tension_n) {
  std::int64_t t = 0;
  for (int b = 1; b <= blocks + 1; ++b) {
    for (int k = 0; k < 63; ++k, t += kExchangeNs) {
      protocol::WinchFeedback f[2];
      f[0].tension_n = static_cast<float>(tension_n(b, k));
      f[1].tension_n = 500.0f;
      if (check.Add(t, f, 2)) return b - 1;
    }
  }
  return 0;
}

TEST(RestCheck, SteadyTensionsAreAtRestAfterTheComparedBlocks) {
  RestCheck check{RestCheckConfig{}};
  // Block 1 has no predecessor; blocks 2 and 3 are the two steady comparisons.
  EXPECT_EQ(BlocksToRest(check, 10, [](int, int) { return 1000.0; }), 3);
  EXPECT_DOUBLE_EQ(check.mean_horizontal_tension_n(0), 1000.0);
  EXPECT_DOUBLE_EQ(check.mean_horizontal_tension_n(1), 500.0);
}

TEST(RestCheck, AStepOfTheBandIsSteadyAndJustAboveItIsNot) {
  const double band = RestCheckConfig{}.steady_n;
  RestCheck at_band{RestCheckConfig{}};
  // Each block 5 N (exactly the band, in float) above the one before: steady.
  EXPECT_EQ(BlocksToRest(at_band, 10, [band](int b, int) { return 1000.0 + band * b; }), 3);
  RestCheck above{RestCheckConfig{}};
  EXPECT_EQ(BlocksToRest(above, 10, [band](int b, int) { return 1000.0 + (band + 0.01) * b; }), 0);
}

TEST(RestCheck, ASwingOfTwiceTheBandIsNotRestAndTenNewtonsOfNoiseIs) {
  RestCheck swing{RestCheckConfig{}};
  const double band = RestCheckConfig{}.steady_n;
  // 1.25 Hz, the period not a multiple of the block (0.8 s against 0.252 s).
  EXPECT_EQ(BlocksToRest(swing, 40,
                         [band](int b, int k) {
                           const double t_s = ((b - 1) * 63 + k) * 4e-3;
                           return 1000.0 + 2 * band * std::sin(2 * M_PI * 1.25 * t_s);
                         }),
            0);
  // The envelope's worst gauge noise, 10 N rms: block means vary by 10 / sqrt(63) = 1.26 N, their differences
  // by 1.78 N; rest within a few blocks (the seed's sequence).
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 10.0);
  RestCheck noisy{RestCheckConfig{}};
  const int at = BlocksToRest(noisy, 40, [&](int, int) { return 1000.0 + noise(rng); });
  EXPECT_GE(at, 3);
  EXPECT_LE(at, 6);
}

TEST(RestCheck, ResetStartsOverAndAChangedWinchCountIsAReset) {
  RestCheck check{RestCheckConfig{}};
  ASSERT_EQ(BlocksToRest(check, 10, [](int, int) { return 1000.0; }), 3);
  check.Reset();
  EXPECT_FALSE(check.at_rest());
  protocol::WinchFeedback f[3];
  EXPECT_FALSE(check.Add(0, f, 0));
  EXPECT_FALSE(check.Add(0, f, RestCheck::kMaxWinches + 1));
}

}  // namespace
}  // namespace cdpr::coordinator
