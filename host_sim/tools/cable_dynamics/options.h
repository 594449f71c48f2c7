// The cable_dynamics tool's command line, parsed and checked: every refusal names the option and its value.
#pragma once

#include <string>

namespace cdpr::cable_dynamics::tool {

struct Options {
  double span_m = 0.0, height_m = 0.0, unstrained_length_m = 0.0;
  double weight_per_length_n_per_m = 0.0, axial_stiffness_n = 0.0;
  double diameter_m = 0.0, drag_coefficient = 0.0, damping_ratio = 0.0;
  int nodes = 21;           // both ends included: nodes - 1 segments
  char motion_axis = '\0';  // 'x', 'y', 'z', or none
  double motion_amplitude_m = 0.0, motion_frequency_hz = 0.0;
  double duration_s = 0.0, output_step_s = 0.01;
  bool help = false;
};

// "" on success, else the message to print (exit code 2).
std::string ParseOptions(int argc, const char* const* argv, Options* out);

const char* Usage();

}  // namespace cdpr::cable_dynamics::tool
