// cable_eval: the firmware cable model behind a line-oriented pipe, so anyone can check it against their own
// reference. Reads "tbx xb zb w EA" per line from stdin, writes "L0 tan_beta_B tan_beta_A C1 nu eta" (%.9g)
// or "error <code-name>" per line, and keeps going. --scalar fixed evaluates with the fixed-point model
// (firmware/cable_fixed) on the inputs rounded to its Q formats (EA0 to whole newtons); it has no C1, so that
// column reads "na", and an input outside its format is "error overflow (<name> = <value> outside ...)".
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "cable/catenary.h"
#include "cable_fixed/fixed_catenary.h"

namespace {

using cdpr::cable::CableEvaluation;
using cdpr::cable::CableProperties;
using cdpr::cable::PlaneEndpoint;
using cdpr::cable::SeriesOrder;
using cdpr::cable::Status;

void Usage() {
  std::fprintf(stderr,
               "usage: cable_eval [--scalar float|double|fixed] [--order 1|2|3]\n"
               "  stdin : one cable per line: tbx_N xb_m zb_m w_N_per_m EA_N\n"
               "  stdout: L0_m tan_beta_B tan_beta_A C1 nu eta   or   error <code-name>\n");
}

// Parses exactly five numbers; anything else on the line is a parse error.
bool ParseLine(const char* line, double values[5]) {
  const char* p = line;
  for (int i = 0; i < 5; ++i) {
    char* end = nullptr;
    errno = 0;
    values[i] = std::strtod(p, &end);
    if (end == p || errno == ERANGE) return false;
    p = end;
  }
  while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') ++p;
  return *p == '\0';
}

template <typename T>
void EvaluateLine(const double v[5], SeriesOrder order) {
  const T tbx = T(v[0]);
  const PlaneEndpoint<T> end{T(v[1]), T(v[2])};
  const CableProperties<T> cable{T(v[3]), T(v[4])};
  CableEvaluation<T> e{};
  Status s = cdpr::cable::Evaluate(tbx, end, cable, order, &e);
  T c1 = T(0);
  if (s == Status::kOk) s = cdpr::cable::IntegrationConstantC1(tbx, end, cable.weight_per_length_n_per_m, &c1);
  if (s != Status::kOk) {
    std::printf("error %s\n", cdpr::cable::Name(s));
    return;
  }
  std::printf("%.9g %.9g %.9g %.9g %.9g %.9g\n", double(e.unstrained_length_m), double(e.tan_beta_b),
              double(e.tan_beta_a), double(c1), double(e.nu), double(e.eta));
}

// value * 2^bits rounded to an int32, or false (and the error line) when it is not finite or out of range.
bool ToFixed(const char* name, double value, int bits, const char* range, std::int32_t* raw) {
  if (!std::isfinite(value)) {
    std::printf("error not_finite\n");
    return false;
  }
  const double scaled = std::nearbyint(std::ldexp(value, bits));
  if (!(scaled >= double(INT32_MIN) && scaled <= double(INT32_MAX))) {
    std::printf("error overflow (%s = %.9g outside %s)\n", name, value, range);
    return false;
  }
  *raw = static_cast<std::int32_t>(scaled);
  return true;
}

void EvaluateFixedLine(const double v[5], SeriesOrder order) {
  namespace fx = cdpr::cable_fixed;
  std::int32_t tbx = 0;
  fx::PlaneEndpoint end{};
  fx::CableProperties cable{};
  // Finiteness of every input first, as the float model checks it.
  for (int i = 0; i < 5; ++i) {
    if (!std::isfinite(v[i])) {
      std::printf("error not_finite\n");
      return;
    }
  }
  if (!ToFixed("tbx_N", v[0], fx::kForceBits, "Q16 N (-32768, 32768)", &tbx) ||
      !ToFixed("xb_m", v[1], fx::kLengthBits, "Q20 m (-2048, 2048)", &end.span_q20) ||
      !ToFixed("zb_m", v[2], fx::kLengthBits, "Q20 m (-2048, 2048)", &end.height_q20) ||
      !ToFixed("w_N_per_m", v[3], fx::kWeightBits, "Q24 N/m (-128, 128)", &cable.weight_per_length_q24) ||
      !ToFixed("EA_N", v[4], 0, "whole newtons below 2^31", &cable.axial_stiffness_n)) {
    return;
  }
  fx::CableEvaluation e{};
  const Status s = fx::Evaluate(tbx, end, cable, order, &e);
  if (s != Status::kOk) {
    std::printf("error %s\n", cdpr::cable::Name(s));
    return;
  }
  std::printf("%.9g %.9g %.9g na %.9g %.9g\n", std::ldexp(e.unstrained_length_q20, -fx::kLengthBits),
              std::ldexp(e.tan_beta_b_q22, -fx::kSlopeBits), std::ldexp(e.tan_beta_a_q22, -fx::kSlopeBits),
              std::ldexp(e.nu_q28, -fx::kNuBits), std::ldexp(e.eta_q31, -fx::kEtaBits));
}

enum class Scalar { kFloat, kDouble, kFixed };

}  // namespace

int main(int argc, char** argv) {
  Scalar scalar = Scalar::kFloat;
  int order = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--scalar" && i + 1 < argc) {
      const std::string v = argv[++i];
      if (v != "float" && v != "double" && v != "fixed") {
        std::fprintf(stderr, "cable_eval: bad --scalar '%s' (expected float, double or fixed)\n", v.c_str());
        return 2;
      }
      scalar = v == "float" ? Scalar::kFloat : v == "double" ? Scalar::kDouble : Scalar::kFixed;
    } else if (arg == "--order" && i + 1 < argc) {
      const std::string v = argv[++i];
      if (v != "1" && v != "2" && v != "3") {
        std::fprintf(stderr, "cable_eval: bad --order '%s' (expected 1, 2 or 3)\n", v.c_str());
        return 2;
      }
      order = v[0] - '0';
    } else if (arg == "--help" || arg == "-h") {
      Usage();
      return 0;
    } else {
      std::fprintf(stderr, "cable_eval: unknown or incomplete argument '%s'\n", arg.c_str());
      Usage();
      return 2;
    }
  }
  char line[4096];
  while (std::fgets(line, sizeof line, stdin) != nullptr) {
    if (std::strchr(line, '\n') == nullptr && !std::feof(stdin)) {
      // An overlong line: drop the rest of it so that one bad line stays one error line.
      int c;
      while ((c = std::getchar()) != '\n' && c != EOF) {
      }
      std::printf("error line_too_long\n");
      continue;
    }
    double v[5];
    if (!ParseLine(line, v)) {
      std::printf("error parse\n");
      continue;
    }
    switch (scalar) {
      case Scalar::kFloat: EvaluateLine<float>(v, static_cast<SeriesOrder>(order)); break;
      case Scalar::kDouble: EvaluateLine<double>(v, static_cast<SeriesOrder>(order)); break;
      case Scalar::kFixed: EvaluateFixedLine(v, static_cast<SeriesOrder>(order)); break;
    }
  }
  return 0;
}
