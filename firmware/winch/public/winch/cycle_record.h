// One control cycle's record (WinchController::last_cycle()).
#pragma once

#include <cstdint>

#include "cable/cable_types.h"
#include "cable/status.h"

namespace cdpr::winch {

// What the last cycle measured and commanded (for the simulator's log, the tests and the MCU image).
struct CycleRecord {
  std::int64_t time_ns = 0;
  float measured_length_m = 0.0f;  // unstrained length from the encoder
  float tension_n = 0.0f;          // at the exit point
  float slope_rad = 0.0f;
  bool measurements_valid = false;                        // encoder, tension and slope all read and in range this cycle
  bool estimate_valid = false;                            // the forward model's result below is this cycle's
  float horizontal_force_n = 0.0f;                        // measured tbx (forward model)
  cable::PlaneEndpoint<float> estimated_end{0.0f, 0.0f};  // B in the cable plane (forward model)
  cable::Status model_status = cable::Status::kOk;        // of the last failing model call
  float setpoint_length_m = 0.0f;                         // interpolated coordinator target at the end of this period
  float target_length_m = 0.0f;                           // after the feedback-tension correction
  float reference_length_m = 0.0f;                        // speed/acceleration limited, for the end of this period
  float reference_velocity_m_per_s = 0.0f;
  float drum_velocity_rad_per_s = 0.0f;  // commanded (0 when not operational)
  float nu = 0.0f;
  float eta = 0.0f;
  std::uint8_t warnings = 0;  // warning:: bits of this cycle
};

}  // namespace cdpr::winch
