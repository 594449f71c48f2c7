#include "sim/drum_model.h"

#include <algorithm>
#include <cmath>

namespace cdpr::sim {

void DrumModel::Step(double dt_s, bool enabled, bool brake_engaged, hal::DrumCommandMode mode, double command,
                     double tension_n) {
  if (brake_engaged) {
    state_.velocity_rad_per_s = 0;
    state_.torque_nm = 0;
    return;
  }
  const double load_nm = spec_.radius_m * tension_n - spec_.damping_nm_s * state_.velocity_rad_per_s;
  double torque = 0;
  if (enabled) {
    if (mode == hal::DrumCommandMode::kTorque) {
      torque = command;
    } else {
      // The torque that makes dw/dt = (w_cmd - w) * 2 pi f, limited to what the drive can give; the step is
      // implicit in w so that a loop bandwidth above 1 / dt stays stable.
      const double k = 2 * M_PI * spec_.velocity_loop_hz;
      const double target = std::clamp(command, -spec_.velocity_limit_rad_per_s, spec_.velocity_limit_rad_per_s);
      const double accel = (target - state_.velocity_rad_per_s) * k / (1 + k * dt_s);
      torque = spec_.inertia_kg_m2 * accel - load_nm;
    }
    torque = std::clamp(torque, -spec_.torque_limit_nm, spec_.torque_limit_nm);
  }
  const double accel = (torque + load_nm) / spec_.inertia_kg_m2;
  // Semi-implicit Euler: velocity first, then the angle with the new velocity.
  state_.velocity_rad_per_s += accel * dt_s;
  state_.angle_rad += state_.velocity_rad_per_s * dt_s;
  state_.torque_nm = torque;
}

}  // namespace cdpr::sim
