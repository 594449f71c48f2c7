// The gauge noise check: quiet at the envelope's noise whatever the platform does, and a gauge turned noisy
// named within a bound, against noise drawn here (sim/random.h's generator is not a dependency of the
// coordinator: a local Box-Muller on std::mt19937_64, whose sequence the standard fixes).
#include "coordinator/gauge_noise_monitor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cdpr::coordinator {
namespace {

constexpr double kPeriodS = 0.004;

class Noise {
 public:
  explicit Noise(std::uint64_t seed) : engine_(seed) {}
  double Normal() {
    const double u1 = 1.0 - Uniform(), u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  double Uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
  std::mt19937_64 engine_;
};

TEST(GaugeNoiseMonitor, StaysQuietAtTheEnvelopesNoiseForTenMinutes) {
  GaugeNoiseMonitor monitor;
  Noise noise(1);
  double largest = 0, sum = 0;
  const int n = static_cast<int>(600 / kPeriodS);
  for (int k = 0; k < n; ++k) {
    EXPECT_FALSE(monitor.Update(2000 + 10 * noise.Normal())) << k;
    if (k * kPeriodS >= 0.25) largest = std::fmax(largest, monitor.noise_rms_n());
    sum += monitor.noise_rms_n();
  }
  EXPECT_NEAR(sum / n, 10.0, 0.3);  // the estimate is the RMS: 3 % covers its bias from the square root
  EXPECT_LT(largest, 14.0);         // measured 13.3 N: 2 N below the limit
}

TEST(GaugeNoiseMonitor, ThePlatformsOwnTensionChangesAreNotNoise) {
  GaugeNoiseMonitor monitor;
  Noise noise(2);
  for (int k = 0; k < 5000; ++k) {
    // 1000 N/s up and down every 2 s (CoGiRo's main trajectory changes its tensions that fast) plus 10 N.
    const double t = k * kPeriodS;
    const double ramp = 1000 * (std::fmod(t, 4.0) < 2 ? std::fmod(t, 2.0) : 2 - std::fmod(t, 2.0));
    EXPECT_FALSE(monitor.Update(1000 + ramp + 10 * noise.Normal())) << k;
  }
}

TEST(GaugeNoiseMonitor, AGaugeTurnedNoisyIsNamedWithinAQuarterSecond) {
  GaugeNoiseMonitor monitor;
  Noise noise(3);
  int k = 0;
  for (; k * kPeriodS < 5.0; ++k) ASSERT_FALSE(monitor.Update(2000 + 10 * noise.Normal()));
  const int failed_at = k;
  // The envelope's mildest noisy gauge: 20 N more, 22.4 N in all.
  while (!monitor.Update(2000 + 10 * noise.Normal() + 20 * noise.Normal())) ++k;
  EXPECT_LE((k - failed_at) * kPeriodS, 0.25);
}

TEST(GaugeNoiseMonitor, NothingIsNamedBeforeAFullWindowOrWhenTurnedOff) {
  GaugeNoiseMonitor monitor;
  // Wild readings from the start: the estimate is above the limit at once, but a window is 63 differences
  // (0.25 s at 4 ms) from the third reading on, so the first 64 readings name nothing and the 65th does.
  for (int k = 0; k < 64; ++k) EXPECT_FALSE(monitor.Update(k % 2 ? 1000 : 1100)) << k;
  EXPECT_GT(monitor.noise_rms_n(), 16.0);
  EXPECT_TRUE(monitor.Update(1000));
  GaugeNoiseConfig off;
  off.noise_limit_n = 0;
  GaugeNoiseMonitor disabled(off);
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(disabled.Update(i % 2 ? 1000 : 1100));
}

}  // namespace
}  // namespace cdpr::coordinator
