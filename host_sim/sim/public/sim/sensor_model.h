// One sensor channel between the plant's true value and what the HAL hands the firmware: offset, white
// noise, quantization, a sample period (the reading is held between samples, with the sample's timestamp),
// and injectable failures (stuck at the last value, extra noise, NaN, reporting a fault).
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
};

enum class SensorFailure { kNone, kStuck, kNoisy, kNotANumber, kReportsFault };

struct SensorFailureSpec {
  SensorFailure kind = SensorFailure::kNone;
  std::int64_t from_ns = std::numeric_limits<std::int64_t>::max();
  double noisy_stddev = 0;  // kNoisy: the noise while failed
};

class SensorChannel {
 public:
  SensorChannel() = default;
  SensorChannel(const SensorSpec& spec, std::uint64_t seed) : spec_(spec), random_(seed) {}
  void SetFailure(const SensorFailureSpec& f) { failure_ = f; }

  // Samples `true_value` when a sample is due at `now_ns`. Returns false when the sensor reports a fault.
  bool Update(double true_value, std::int64_t now_ns) {
    const bool failed = now_ns >= failure_.from_ns;
    if (failed && failure_.kind == SensorFailure::kReportsFault) return false;
    if (has_sample_ && now_ns - sample_time_ns_ < spec_.sample_period_ns) return true;
    // A stuck sensor (frozen converter, dead bus to the gauge) delivers no new sample: the driver keeps
    // returning the last one, with its old timestamp.
    if (failed && failure_.kind == SensorFailure::kStuck && has_sample_) return true;
    double v = true_value + spec_.offset;
    if (spec_.noise_stddev > 0) v += spec_.noise_stddev * random_.Normal();
    if (failed && failure_.kind == SensorFailure::kNoisy) v += failure_.noisy_stddev * random_.Normal();
    if (spec_.quantum > 0) v = std::round(v / spec_.quantum) * spec_.quantum;
    if (failed && failure_.kind == SensorFailure::kNotANumber) v = std::numeric_limits<double>::quiet_NaN();
    value_ = v;
    sample_time_ns_ = now_ns;
    has_sample_ = true;
    return true;
  }

  double value() const { return value_; }
  std::int64_t sample_time_ns() const { return sample_time_ns_; }
  bool has_sample() const { return has_sample_; }

 private:
  SensorSpec spec_;
  SensorFailureSpec failure_;
  Random random_;
  double value_ = 0;
  std::int64_t sample_time_ns_ = 0;
  bool has_sample_ = false;
};

}  // namespace cdpr::sim
