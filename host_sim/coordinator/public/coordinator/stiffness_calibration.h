// The coordinator's EA0 calibration at rest: the winches' feedback averaged over the first duration_s of the
// start hold, fitted by StiffnessEstimator (stiffness_estimator.h), then the corrected model's lengths faded in
// over ramp_s (a step of several mm in every L0 target would jolt the platform). The accepted estimate is
// also what the simulation writes to every winch's cable_axial_stiffness_n (DBC key 49) during the run, which
// the firmware takes while operational without a step; with tension feedback the winches' EA0 scales the
// loop gain of their correction (docs/feedback_design.md, docs/robustness.md).
#pragma once

#include <string>

#include "coordinator/stiffness_estimator.h"
#include "robot/pose.h"
#include "robot/robot_model.h"

namespace cdpr::coordinator {

struct StiffnessCalibrationConfig {
  double duration_s = 0;  // of averaging from the start of the trajectory; 0: no calibration
  double ramp_s = 0.5;    // of the fade from the old to the corrected model's lengths
  StiffnessEstimatorConfig estimator;
};

// "" when usable; else a message naming the first bad parameter (duration_s, ramp_s, or the estimator's).
std::string CheckStiffnessCalibrationConfig(const StiffnessCalibrationConfig& config);

class StiffnessCalibration {
 public:
  bool Init(const robot::RobotModel& model, const StiffnessCalibrationConfig& config, std::string* error);
  bool enabled() const { return config_.duration_s > 0; }

  // Once per setpoint at trajectory time t_s, the platform held at `planned` meanwhile. While t_s <
  // duration_s a sample (tension, slope, L0 per cable; null when not every winch has fed back anew) is
  // added; at the first call with t_s >= duration_s the fit is made, once.
  void Step(double t_s, const double* tension_n, const double* slope_rad, const double* unstrained_length_m,
            const robot::Pose& planned);

  bool solved() const { return solved_; }
  bool accepted() const { return solved_ && estimate_.status == StiffnessEstimateStatus::kOk; }
  // The share of the corrected model's lengths at t_s: 0 until an accepted fit, then a smoothstep to 1.
  double CorrectedShare(double t_s) const;
  // The model with EA0 corrected (the configured one until accepted).
  const robot::RobotModel& corrected_model() const { return corrected_; }
  const StiffnessEstimate& estimate() const { return estimate_; }
  const std::string& message() const { return message_; }  // why the fit was not accepted

 private:
  StiffnessCalibrationConfig config_;
  StiffnessEstimator estimator_;
  robot::RobotModel corrected_;
  StiffnessEstimate estimate_;
  std::string message_;
  bool solved_ = false;
  double solved_at_s_ = 0;
};

}  // namespace cdpr::coordinator
