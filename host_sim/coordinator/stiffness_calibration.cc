#include "coordinator/stiffness_calibration.h"

#include <cmath>
#include <cstdio>

#include "coordinator/smooth_step.h"

namespace cdpr::coordinator {

std::string CheckStiffnessCalibrationConfig(const StiffnessCalibrationConfig& c) {
  char text[160];
  if (!std::isfinite(c.duration_s) || c.duration_s < 0) {
    std::snprintf(text, sizeof text, "stiffness calibration: duration_s = %g must be finite and >= 0", c.duration_s);
    return text;
  }
  if (!std::isfinite(c.ramp_s) || c.ramp_s <= 0) {
    std::snprintf(text, sizeof text, "stiffness calibration: ramp_s = %g must be finite and > 0", c.ramp_s);
    return text;
  }
  return CheckStiffnessEstimatorConfig(c.estimator);
}

bool StiffnessCalibration::Init(const robot::RobotModel& model, const StiffnessCalibrationConfig& config,
                                std::string* error) {
  const std::string bad = CheckStiffnessCalibrationConfig(config);
  if (!bad.empty()) {
    *error = bad;
    return false;
  }
  config_ = config;
  corrected_ = model;
  solved_ = false;
  estimate_ = StiffnessEstimate{};
  message_.clear();
  return !enabled() || estimator_.Init(model, config.estimator, error);
}

void StiffnessCalibration::Step(double t_s, const double* tension_n, const double* slope_rad,
                                const double* unstrained_length_m, const robot::Pose& planned) {
  if (!enabled() || solved_) return;
  if (t_s < config_.duration_s) {
    // A sample the estimator refuses (a NaN from a failed sensor) is left out; the fit sees fewer samples.
    std::string ignored;
    if (tension_n != nullptr) (void)estimator_.AddSample(tension_n, slope_rad, unstrained_length_m, &ignored);
    return;
  }
  solved_ = true;
  solved_at_s_ = t_s;
  estimator_.Solve(planned, &estimate_, &message_);
  if (accepted()) corrected_.cable.axial_stiffness_n = estimate_.axial_stiffness_n;
}

double StiffnessCalibration::CorrectedShare(double t_s) const {
  if (!accepted()) return 0;
  return SmoothStep((t_s - solved_at_s_) / config_.ramp_s);
}

}  // namespace cdpr::coordinator
