// What one cable's sensors should read at one pose under a trial set of unknowns: the exact elastic catenary
// (tension and slope at A) or a straight elastic cable (its chord against the stretched encoder length); and,
// for the platform's statics, the wrench the catenary puts on the platform. Private to the calibration module.
#pragma once

#include "calibration/gauge.h"
#include "calibration/measurements.h"
#include "catenary/catenary.h"
#include "robot/robot_model.h"

namespace cdpr::calibration::internal {

struct CableTrial {
  robot::Vector3 exit_point_m = robot::Vector3::Zero();
  double encoder_zero_m = 0;
  double axial_stiffness_factor = 1;
  double tension_gain_error = 0;  // the gauge reads (1 + gain error) x the tension
  robot::Pose pose;
};

inline constexpr int kMaxResidualsPerCable = 2;

inline int ResidualsPerCable(CableModel model) { return model == CableModel::kElasticCatenary ? 2 : 1; }

// The force (N) and the moment about the platform's reference point P (N m) that one cable puts on the
// platform, in the world frame.
struct PlatformWrench {
  robot::Vector3 force_n = robot::Vector3::Zero();
  robot::Vector3 moment_n_m = robot::Vector3::Zero();
};

// The predicted minus the measured values, unweighted (N and rad, or m). false when the catenary has no
// solution for this trial (an unstrained length <= 0, a cable through its exit point). `warm` (in/out): the
// previous solution of this pose and cable, or one with H = 0. `on_platform` (optional, the catenary only):
// the cable's wrench on the platform; false when the cable is vertical (no plane to put it in).
bool PredictionError(const robot::RobotModel& nominal, CableModel model, int cable, const CableTrial& trial,
                     const CableSample& measured, catenary::CatenarySolution<double>* warm,
                     double error[kMaxResidualsPerCable], PlatformWrench* on_platform = nullptr);

}  // namespace cdpr::calibration::internal
