// The robot file a calibration implies, in the format of host_sim/data: the source file with its
// exit_points_A and cable_axial_stiffness_factor replaced by the calibration's, and the encoder zeros and the
// gauges' calibration (per-winch parameters, which go to the winches) under "calibration"; with `sigmas`, also
// one sigma of each gauge quantity the fit solved for ("tension_offset_sigma_n", "tension_gain_sigma",
// "slope_offset_sigma_rad"), what the coordinator's gauge cross-check then tolerates (docs/robustness.md).
#pragma once

#include <string>

#include "calibration/measurements.h"
#include "calibration/solver.h"

namespace cdpr::calibration {

// false with `error` naming the file that could not be read or written.
bool WriteCalibratedRobotFile(const std::string& source_path, const std::string& out_path,
                              const CalibrationParameters& p, std::string* error,
                              const Identifiability* sigmas = nullptr);

}  // namespace cdpr::calibration
