#include "drum_plant.h"

namespace cdpr::target_tests {

void DrumPlant::Advance(const hal::testing::FakeDrumActuator& drum, float dt_s) {
  const float command = drum.GetStatus().brake_engaged ? 0.0f : drum.last_velocity_rad_per_s();
  speed_rad_per_s_ += (command - speed_rad_per_s_) * (dt_s / (lag_s_ + dt_s));
  if (drum.GetStatus().brake_engaged) speed_rad_per_s_ = 0.0f;
  fraction_ += speed_rad_per_s_ * dt_s * counts_per_rad_;
  const auto whole = static_cast<std::int32_t>(fraction_);
  counts_ += whole;
  fraction_ -= static_cast<float>(whole);
}

}  // namespace cdpr::target_tests
