// What a self-calibration run collects and what it solves for. At each held pose, per cable, the winch's
// own sensors at the exit point A_i: the encoder's unstrained length, the tension and the slope of the cable
// leaving A_i (atan(FAz / H), the plant's sense: sim/plant.h).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "robot/pose.h"
#include "robot/types.h"

namespace cdpr::calibration {

struct CableSample {
  double encoder_length_m = 0;  // the L0 the winch reports: the true L0 + its encoder zero error
  double tension_n = 0;         // |tau| at A
  double slope_rad = 0;         // atan(FAz / H) at A
};

struct PoseSamples {
  robot::Pose commanded;  // where the platform was sent: the solver's starting point for the pose
  int cable_count = 0;
  std::array<CableSample, robot::kMaxCables> cable{};
};

// One standard deviation of each sensor's white noise: the weights of the fit and the scale of its sigmas.
struct SensorNoise {
  double tension_n = 0;
  double slope_rad = 0;
  double encoder_m = 0;  // the encoder's quantum / sqrt(12) and its noise
};

// Per cable, what the calibration finds: its exit point, its encoder's zero error (the same sense as the
// plant's: > 0 reads more cable than there is) and its EA0 as a factor on the robot file's; when the fit
// solves for them (CalibrationOptions::solve_sensor_offsets), its tension gauge's and slope sensor's offsets
// (the reading minus the truth); when it solves for the gains (CalibrationOptions::solve_gauge_gains), its
// tension gauge's gain error (the gauge reads (1 + gain error) x the tension).
struct CableCalibration {
  robot::Vector3 exit_point_m = robot::Vector3::Zero();
  double encoder_zero_m = 0;
  double axial_stiffness_factor = 1;
  double tension_offset_n = 0;
  double slope_offset_rad = 0;
  double tension_gain_error = 0;
};

struct CalibrationParameters {
  int cable_count = 0;
  std::array<CableCalibration, robot::kMaxCables> cable{};
};

}  // namespace cdpr::calibration
