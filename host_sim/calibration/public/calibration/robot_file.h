// The robot file a calibration implies, in the format of host_sim/data: the source file with its
// exit_points_A and cable_axial_stiffness_factor replaced by the calibration's, and the encoder zeros (per-winch
// parameters, which go to the winches) under "calibration".
#pragma once

#include <string>

#include "calibration/measurements.h"

namespace cdpr::calibration {

// false with `error` naming the file that could not be read or written.
bool WriteCalibratedRobotFile(const std::string& source_path, const std::string& out_path,
                              const CalibrationParameters& p, std::string* error);

}  // namespace cdpr::calibration
