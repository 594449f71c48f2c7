// The winch image's drum: turns at the speed the controller commands (through the HAL's fake drum
// actuator), what the fake encoder reads.
#pragma once

#include <cstdint>

#include "hal/testing/fake_drum.h"

namespace cdpr::target_tests {

// The drum: its speed follows the command with a first-order lag (the drive's speed loop), its position is
// what the encoder reads. Float counts plus an integer part keep micrometre resolution over many turns.
class DrumPlant {
 public:
  DrumPlant(float counts_per_rad, float lag_s) : counts_per_rad_(counts_per_rad), lag_s_(lag_s) {}
  void SetCounts(std::int64_t counts) { counts_ = counts; }
  // Advances by dt_s under the actuator's present command.
  void Advance(const hal::testing::FakeDrumActuator& drum, float dt_s);
  std::int64_t counts() const { return counts_; }

 private:
  float counts_per_rad_;
  float lag_s_;
  float speed_rad_per_s_ = 0.0f;
  float fraction_ = 0.0f;  // counts not yet whole
  std::int64_t counts_ = 0;
};

}  // namespace cdpr::target_tests
