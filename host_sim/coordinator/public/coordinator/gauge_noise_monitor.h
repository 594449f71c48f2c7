// One tension gauge's noise as the coordinator sees it in the winch's feedback, against the most the loop is
// designed for: a gauge that turns noisy (a loose connector, a damaged shield) is named before its noise
// reaches the lengths. The estimate is the RMS of the second differences of consecutive fed-back tensions,
// one per exchange period T, over sqrt(6) (t_k - 2 t_k-1 + t_k-2 of independent samples has sqrt(6) times
// their noise), as an exponentially weighted mean over `window_s`. The second difference cancels the
// platform's own tension ramps and leaves (2 pi f T)^2 of a swing at f: 0.016 of a 5 Hz cable mode.
#pragma once

#include <cmath>

namespace cdpr::coordinator {

struct GaugeNoiseConfig {
  // Above the tolerance envelopes' 10 N RMS (host_sim/data/*_tolerances.json) by what the estimate itself
  // scatters: over 10 minutes of 10 N it reached 13.3 N (gauge_noise_monitor_test.cc), and the envelope's
  // mildest noisy gauge (20 N more, 22.4 N in all) crosses 16 N within a quarter second. 0 turns it off.
  double noise_limit_n = 16.0;
  double window_s = 0.25;
  double exchange_period_s = 0.004;
};

class GaugeNoiseMonitor {
 public:
  GaugeNoiseMonitor() = default;
  explicit GaugeNoiseMonitor(const GaugeNoiseConfig& config) : config_(config) {}

  // One fed-back tension. true when the estimate is above the limit, once a full window has been seen.
  bool Update(double tension_n) {
    if (readings_ >= 2) {
      const double d2 = tension_n - 2 * previous_n_ + before_previous_n_;
      const double alpha = config_.exchange_period_s / config_.window_s;
      mean_square_ += alpha * (d2 * d2 / 6 - mean_square_);
      ++samples_;
    }
    before_previous_n_ = previous_n_;
    previous_n_ = tension_n;
    ++readings_;
    // A full window: ceil(window / period) second differences (63 for 0.25 s at 4 ms).
    const long window = static_cast<long>(std::ceil(config_.window_s / config_.exchange_period_s - 1e-9));
    return config_.noise_limit_n > 0 && samples_ >= window && noise_rms_n() > config_.noise_limit_n;
  }

  double noise_rms_n() const { return std::sqrt(mean_square_); }
  // Starts over (a winch that restarted: its first sample is no difference of the old ones).
  void Reset() { *this = GaugeNoiseMonitor(config_); }

 private:
  GaugeNoiseConfig config_;
  double previous_n_ = 0, before_previous_n_ = 0;
  double mean_square_ = 0;
  long samples_ = 0;  // second differences seen
  long readings_ = 0;
};

}  // namespace cdpr::coordinator
