#include "options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

namespace cdpr::cable_dynamics::tool {

namespace {

// How each numeric option may be: > 0, >= 0, or any finite value.
enum class Range { kPositive, kNonNegative, kAny };

struct NumericOption {
  double Options::*field;
  Range range;
  bool required;
};

const std::map<std::string, NumericOption>& NumericOptions() {
  static const std::map<std::string, NumericOption> options = {
      {"--span", {&Options::span_m, Range::kPositive, true}},
      {"--height", {&Options::height_m, Range::kAny, true}},
      {"--unstrained-length", {&Options::unstrained_length_m, Range::kPositive, true}},
      {"--weight-per-length", {&Options::weight_per_length_n_per_m, Range::kPositive, true}},
      {"--axial-stiffness", {&Options::axial_stiffness_n, Range::kPositive, true}},
      {"--diameter", {&Options::diameter_m, Range::kNonNegative, false}},
      {"--drag-coefficient", {&Options::drag_coefficient, Range::kNonNegative, false}},
      {"--damping-ratio", {&Options::damping_ratio, Range::kNonNegative, false}},
      {"--duration", {&Options::duration_s, Range::kPositive, true}},
      {"--output-step", {&Options::output_step_s, Range::kPositive, false}},
  };
  return options;
}

// The whole text must be one finite number.
bool ToNumber(const std::string& text, double* out) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

std::string CheckRange(const std::string& flag, const std::string& text, double v, Range range) {
  if (range == Range::kPositive && !(v > 0.0)) return flag + ": '" + text + "' must be > 0";
  if (range == Range::kNonNegative && !(v >= 0.0)) return flag + ": '" + text + "' must be >= 0";
  return "";
}

// AXIS:AMPLITUDE_M:FREQUENCY_HZ, e.g. x:0.005:2
std::string ParseMotion(const std::string& text, Options* o) {
  const std::string bad = "--end-motion: '" + text + "' ";
  const size_t first = text.find(':'), second = text.find(':', first == std::string::npos ? 0 : first + 1);
  if (first != 1 || second == std::string::npos) return bad + "is not x|y|z:AMPLITUDE_M:FREQUENCY_HZ";
  const char axis = text[0];
  if (axis != 'x' && axis != 'y' && axis != 'z') return bad + "has axis '" + text.substr(0, 1) + "' (x, y or z)";
  double amplitude = 0.0, frequency = 0.0;
  const std::string amplitude_text = text.substr(2, second - 2), frequency_text = text.substr(second + 1);
  if (!ToNumber(amplitude_text, &amplitude) || amplitude < 0.0) {
    return bad + "has amplitude '" + amplitude_text + "' (a finite number >= 0, m)";
  }
  if (!ToNumber(frequency_text, &frequency) || !(frequency > 0.0)) {
    return bad + "has frequency '" + frequency_text + "' (a finite number > 0, Hz)";
  }
  o->motion_axis = axis;
  o->motion_amplitude_m = amplitude;
  o->motion_frequency_hz = frequency;
  return "";
}

}  // namespace

const char* Usage() {
  return "usage: cable_dynamics --span X --height Z --unstrained-length L0 --weight-per-length W\n"
         "         --axial-stiffness EA [--diameter D --drag-coefficient CD --damping-ratio ZETA] [--nodes N]\n"
         "         [--end-motion x|y|z:AMPLITUDE_M:FREQUENCY_HZ] --duration T [--output-step DT]\n"
         "One lumped-mass cable, end A fixed at the origin, end B at (X, 0, Z) plus the motion, z up, SI units.\n"
         "N nodes (both ends included, default 21), air 1.2 kg/m^3, g = 9.81 m/s^2, output step 0.01 s.\n"
         "ZETA: the axial damping ratio of each segment (MoorDyn's negative BA), default 0; drag needs D and CD.\n"
         "Starts at rest in its static equilibrium. CSV on stdout: t_s,tension_a_n,tension_b_n,b_x_m,b_y_m,b_z_m\n";
}

std::string ParseOptions(int argc, const char* const* argv, Options* out) {
  Options o;
  std::set<std::string> seen;
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      o.help = true;
      *out = o;
      return "";
    }
    const auto numeric = NumericOptions().find(flag);
    if (numeric == NumericOptions().end() && flag != "--nodes" && flag != "--end-motion") {
      return "unknown option '" + flag + "'";
    }
    if (i + 1 >= argc) return "missing value after " + flag;
    if (!seen.insert(flag).second) return "option " + flag + " given twice";
    const std::string text = argv[i + 1];
    if (flag == "--end-motion") {
      if (std::string bad = ParseMotion(text, &o); !bad.empty()) return bad;
      continue;
    }
    double v = 0.0;
    if (!ToNumber(text, &v)) return flag + ": '" + text + "' is not a finite number";
    if (flag == "--nodes") {
      if (v != std::floor(v) || v < 3.0 || v > 10000.0)
        return "--nodes: '" + text + "' must be a whole number 3..10000";
      o.nodes = static_cast<int>(v);
      continue;
    }
    if (std::string bad = CheckRange(flag, text, v, numeric->second.range); !bad.empty()) return bad;
    o.*(numeric->second.field) = v;
  }
  for (const auto& [flag, option] : NumericOptions()) {
    if (option.required && seen.count(flag) == 0) return "missing option " + flag;
  }
  *out = o;
  return "";
}

}  // namespace cdpr::cable_dynamics::tool
