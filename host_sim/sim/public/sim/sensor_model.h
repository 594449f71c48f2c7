// One sensor channel between the plant's true value and what the HAL hands the firmware: gain error, offset,
// white noise, quantization, a delay, a sample period (the reading is held between samples, with the sample's
// timestamp), and injectable failures (stuck at the last value, extra noise, a drift, NaN, reporting a fault).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

#include "sim/random.h"

namespace cdpr::sim {

struct SensorSpec {
  double offset = 0;        // added to the true value
  double noise_stddev = 0;  // white Gaussian
  double quantum = 0;       // resolution (0: none)
  std::int64_t sample_period_ns = 1'000'000;
  double gain_error = 0;  // relative: the reading is (1 + gain_error) x the true value (+ offset, noise)
  // The converter's and filter's latency: the sample taken at t reads the true value of t - delay_ns,
  // interpolated linearly between the two last true values handed in (so at most one update period back).
  std::int64_t delay_ns = 0;
};

enum class SensorFailure { kNone, kStuck, kNoisy, kDrifting, kNotANumber, kReportsFault };

struct SensorFailureSpec {
  SensorFailure kind = SensorFailure::kNone;
  std::int64_t from_ns = std::numeric_limits<std::int64_t>::max();
  double noisy_stddev = 0;  // kNoisy: the noise while failed
  double drift_per_s = 0;   // kDrifting: the offset grows by this much per second from from_ns
};

// One winch's sensors where they are not `PlantConfig::sensors` (a tolerance sample's truth): its own
// tension and slope channels and its encoder's zero error (the drum's zero was homed that far off).
struct WinchSensorTruth {
  SensorSpec tension;
  SensorSpec slope;
  double encoder_zero_error_m = 0;  // > 0: the encoder reads that much more cable paid out than there is
};

class SensorChannel {
 public:
  SensorChannel() = default;
  SensorChannel(const SensorSpec& spec, std::uint64_t seed) : spec_(spec), random_(seed) {}
  void SetFailure(const SensorFailureSpec& f) { failure_ = f; }

  // Samples `true_value` when a sample is due at `now_ns`. Returns false when the sensor reports a fault.
  bool Update(double true_value, std::int64_t now_ns) {
    const double delayed = Delayed(true_value, now_ns);  // every call: the history the delay reads
    const bool failed = now_ns >= failure_.from_ns;
    if (failed && failure_.kind == SensorFailure::kReportsFault) return false;
    if (has_sample_ && now_ns - sample_time_ns_ < spec_.sample_period_ns) return true;
    // A stuck sensor (frozen converter, dead bus to the gauge) delivers no new sample: the driver keeps
    // returning the last one, with its old timestamp.
    if (failed && failure_.kind == SensorFailure::kStuck && has_sample_) return true;
    double v = (1 + spec_.gain_error) * delayed + spec_.offset;
    if (spec_.noise_stddev > 0) v += spec_.noise_stddev * random_.Normal();
    if (failed && failure_.kind == SensorFailure::kNoisy) v += failure_.noisy_stddev * random_.Normal();
    if (failed && failure_.kind == SensorFailure::kDrifting) {
      v += failure_.drift_per_s * static_cast<double>(now_ns - failure_.from_ns) * 1e-9;
    }
    if (spec_.quantum > 0) v = std::round(v / spec_.quantum) * spec_.quantum;
    if (failed && failure_.kind == SensorFailure::kNotANumber) v = std::numeric_limits<double>::quiet_NaN();
    value_ = v;
    sample_time_ns_ = now_ns;
    has_sample_ = true;
    return true;
  }

  double value() const { return value_; }
  std::int64_t sample_time_ns() const { return sample_time_ns_; }

 private:
  // The true value at now_ns - delay_ns, from this call's and the previous call's true values.
  double Delayed(double true_value, std::int64_t now_ns) {
    double delayed = true_value;
    if (spec_.delay_ns > 0 && have_previous_ && now_ns > previous_ns_) {
      const double back =
          std::fmin(1.0, static_cast<double>(spec_.delay_ns) / static_cast<double>(now_ns - previous_ns_));
      delayed = true_value + back * (previous_true_ - true_value);
    }
    previous_true_ = true_value;
    previous_ns_ = now_ns;
    have_previous_ = true;
    return delayed;
  }

  SensorSpec spec_;
  SensorFailureSpec failure_;
  Random random_;
  double value_ = 0;
  std::int64_t sample_time_ns_ = 0;
  bool has_sample_ = false;
  double previous_true_ = 0;
  std::int64_t previous_ns_ = 0;
  bool have_previous_ = false;
};

}  // namespace cdpr::sim
