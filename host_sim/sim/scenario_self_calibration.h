// The scenario loader's reading of "self_calibration" (sim/self_calibration_config.h). Private to cdpr_sim_lib.
#pragma once

#include <string>

#include "json_object.h"
#include "sim/self_calibration_config.h"

namespace cdpr::sim {

// false with `error` naming the key or value at fault; `out` is enabled on success.
bool ReadSelfCalibration(const Json& j, SelfCalibrationConfig* out, std::string* error);

}  // namespace cdpr::sim
