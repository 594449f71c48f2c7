// The cables' axial stiffness EA0 and the platform pose from what the winches measure at rest
// (docs/feedback_design.md section 4): each winch reports |tau_A|, the slope at A and its unstrained length
// L0 (encoder). With the load as planned a wrong EA0 leaves the tensions as planned, so tension feedback
// cannot see it; but the tensions and slopes of m cables are 2 m numbers for the 6 (3) pose unknowns and one
// common factor on EA0: an overdetermined fit.
//
// Model of one measurement: the pose gives A_i -> B_i in the cable's plane (robot/inverse_kinematics.h); the
// exact elastic catenary (papers/000 (1)-(3), host_sim/catenary) with the measured L0 and EA0 = EA0_model / q
// gives the force at A, hence |tau_A| and atan2(FAz, H). Unknowns: the pose and the compliance factor q
// (the stretch is linear in q). Weighted Gauss-Newton on the samples' means, weights 1 / (sigma^2 / N):
// at rest the mean of N independent samples is the same fit with the noise divided by sqrt(N), and the
// covariance of the estimate is (J^T J)^-1 of the whitened Jacobian.
#pragma once

#include <string>

#include "robot/pose.h"
#include "robot/robot_model.h"
#include "robot/types.h"

namespace cdpr::coordinator {

struct StiffnessEstimatorConfig {
  double tension_noise_n = 2.0;     // 1-sigma of one tension sample as fed back (sensor and frame quantum)
  double slope_noise_rad = 2.1e-4;  // 1-sigma of one slope sample (0.2 mrad sensor, 0.2 mrad frame step)
  int min_samples = 50;             // fewer: kTooFewSamples
  // The estimate is refused (kNotObservable) when its predicted 1-sigma exceeds this share of EA0.
  double max_stiffness_sigma = 0.005;
  // And (kInconsistent) when the whitened residual RMS exceeds this: the measurements do not fit a platform
  // at rest with one EA0 factor (a sensor offset, a platform still moving, a wrong mass is not seen).
  double max_residual_rms = 4.0;
  double stiffness_factor_min = 0.5;  // plausible EA0_est / EA0_model; outside: kOutOfRange
  double stiffness_factor_max = 2.0;
  int max_iterations = 20;
};

// "" when every parameter is finite and in range; else a message naming the first bad one and its value.
std::string CheckStiffnessEstimatorConfig(const StiffnessEstimatorConfig& config);

enum class StiffnessEstimateStatus {
  kOk = 0,
  kNone,  // not solved yet
  kTooFewSamples,
  kCableFailed,  // a cable's catenary has no solution at some iterate (the message names it)
  kNotConverged,
  kNotObservable,  // predicted sigma above max_stiffness_sigma
  kInconsistent,   // residual RMS above max_residual_rms
  kOutOfRange,     // factor outside [stiffness_factor_min, stiffness_factor_max]
};
const char* Name(StiffnessEstimateStatus s);

struct StiffnessEstimate {
  StiffnessEstimateStatus status = StiffnessEstimateStatus::kNone;
  robot::Pose pose;                   // of the platform frame P
  double stiffness_factor = 1;        // EA0_est / EA0_model = 1 / q
  double stiffness_factor_sigma = 0;  // predicted 1-sigma from the stated noise and the samples
  double axial_stiffness_n = 0;       // EA0_est
  double position_sigma_m = 0;        // predicted 1-sigma of |P| (root of the trace of its covariance)
  double residual_rms = 0;            // whitened: about 1 when the noise is as stated
  int samples = 0;
  int iterations = 0;
};

// Accumulates samples of one platform at rest and fits (pose, EA0 factor) to their means.
class StiffnessEstimator {
 public:
  // `model` is what the coordinator believes (its EA0 is the one the factor multiplies). The config must
  // pass CheckStiffnessEstimatorConfig (Init says why not).
  bool Init(const robot::RobotModel& model, const StiffnessEstimatorConfig& config, std::string* error);

  void Reset();
  // One sample per cable: |tau_A| (N), slope at A (rad), L0 (m). false (nothing added) with `error` naming
  // the cable and value when one is not finite or the tension or length is not positive.
  bool AddSample(const double* tension_n, const double* slope_rad, const double* unstrained_length_m,
                 std::string* error);
  int samples() const { return samples_; }

  // Fits from `start` (the planned pose). out->status says whether the estimate may be used; `error`
  // explains anything but kOk.
  void Solve(const robot::Pose& start, StiffnessEstimate* out, std::string* error) const;

 private:
  robot::RobotModel model_;
  StiffnessEstimatorConfig config_;
  bool ready_ = false;
  int samples_ = 0;
  robot::CableVector tension_sum_, slope_sum_, length_sum_;
};

}  // namespace cdpr::coordinator
