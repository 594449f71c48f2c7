// catenary: the exact elastic catenary of one cable from the command line, one JSON object per call.
//   catenary forward --span X --height Z --length L0 --ea EA --w W
//       -> {"H":..,"FAz":..,"FBz":..,"iterations":..}
//   catenary inverse --span X --height Z --horizontal-force H --ea EA --w W
//       -> {"L0":..,"FAz":..,"FBz":..,"iterations":..}
// A at (0,0), B at (X,Z), X > 0, z up; FAz, FBz: vertical components of the force the cable exerts on end A
// and on end B, positive upward. --ea inf is an inextensible cable. Bad arguments: a message naming the bad
// value on stderr, exit code 2; a solve that does not converge: exit code 1.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

#include "catenary/catenary.h"

namespace {

constexpr int kBadArguments = 2;

void Usage(FILE* to) {
  std::fputs(
      "usage: catenary forward --span X --height Z --length L0 --ea EA --w W\n"
      "       catenary inverse --span X --height Z --horizontal-force H --ea EA --w W\n"
      "SI units (m, N, N/m). --ea inf: inextensible cable.\n",
      to);
}

int Fail(const std::string& message) {
  std::fprintf(stderr, "catenary: %s\n", message.c_str());
  return kBadArguments;
}

// A finite or (for --ea) infinite number; anything else is reported with the flag and the text given.
bool ParseNumber(const std::string& flag, const std::string& text, bool allow_inf, double* out, std::string* error) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0' || errno == ERANGE || std::isnan(v) ||
      (std::isinf(v) && !allow_inf)) {
    *error = "bad value for " + flag + ": '" + text + "' is not a " + (allow_inf ? "number" : "finite number");
    return false;
  }
  *out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using cdpr::catenary::CatenarySolution;
  using cdpr::catenary::Status;
  if (argc < 2) {
    Usage(stderr);
    return kBadArguments;
  }
  const std::string mode = argv[1];
  if (mode == "--help" || mode == "-h") {
    Usage(stdout);
    return 0;
  }
  if (mode != "forward" && mode != "inverse") return Fail("unknown mode '" + mode + "' (forward or inverse)");
  const char* force_flag = mode == "forward" ? "--length" : "--horizontal-force";
  std::map<std::string, double> values;
  for (int i = 2; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag != "--span" && flag != "--height" && flag != "--ea" && flag != "--w" && flag != force_flag) {
      return Fail("unknown option '" + flag + "' for " + mode);
    }
    if (i + 1 >= argc) return Fail("missing value after " + flag);
    if (values.count(flag) != 0) return Fail("option " + flag + " given twice");
    std::string error;
    double v = 0;
    if (!ParseNumber(flag, argv[i + 1], flag == "--ea", &v, &error)) return Fail(error);
    values[flag] = v;
  }
  for (const char* flag : {"--span", "--height", "--ea", "--w", force_flag}) {
    if (values.count(flag) == 0) return Fail(std::string("missing option ") + flag);
  }
  const double span = values["--span"], height = values["--height"], ea = values["--ea"], w = values["--w"];
  const double given = values[force_flag];
  auto positive = [](const char* flag, double v) {
    return Fail(std::string("bad value for ") + flag + ": " + std::to_string(v) + " must be > 0");
  };
  if (!(span > 0)) return positive("--span", span);
  if (!(ea > 0)) return positive("--ea", ea);
  if (!(w > 0)) return positive("--w", w);
  if (!(given > 0)) return positive(force_flag, given);

  CatenarySolution<double> s;
  const cdpr::catenary::PlaneEndpoint<double> end{span, height};
  const cdpr::catenary::CableProperties<double> cable{w, ea};
  const Status status = mode == "forward" ? cdpr::catenary::SolveForward<double>(end, given, cable, nullptr, &s)
                                          : cdpr::catenary::SolveInverse<double>(end, given, cable, nullptr, &s);
  if (status == Status::kNoSolution) {
    return Fail(mode == "forward"
                    ? "bad value for --length: " + std::to_string(given) +
                          " is not longer than the chord, and an inextensible cable (--ea inf) cannot stretch"
                    : "bad value for --horizontal-force: " + std::to_string(given) +
                          " is too small for this span (w X / H above 600)");
  }
  if (status != Status::kOk) {
    std::fprintf(stderr, "catenary: solve failed: %s\n", cdpr::catenary::Name(status));
    return 1;
  }
  if (mode == "forward") {
    std::printf("{\"H\":%.17g,\"FAz\":%.17g,\"FBz\":%.17g,\"iterations\":%d}\n", s.horizontal_force_n,
                s.vertical_force_a_n, s.vertical_force_b_n, s.iterations);
  } else {
    std::printf("{\"L0\":%.17g,\"FAz\":%.17g,\"FBz\":%.17g,\"iterations\":%d}\n", s.unstrained_length_m,
                s.vertical_force_a_n, s.vertical_force_b_n, s.iterations);
  }
  return 0;
}
