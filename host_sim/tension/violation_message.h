// The text of a kInfeasible result: which bounds the least-violating point exceeds and by how much.
#pragma once

#include <cstdio>
#include <string>

#include "tension/problem.h"

namespace cdpr::tension {

// %.9g: enough digits to name a value, none of std::to_string's fixed six decimals (1e-7 -> "0.000000").
inline std::string Num(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

inline std::string ViolationMessage(const TensionProblem& p, const Distribution& d, const char* quantity) {
  std::string text = std::string("no ") + quantity + " in [" + Num(p.tension_min_n) + ", " + Num(p.tension_max_n) +
                     "] N balances the wrench; the least-violating point exceeds";
  for (int i = 0; i < d.violated_count; ++i) {
    const ViolatedBound& v = d.violated[static_cast<std::size_t>(i)];
    text += std::string(i == 0 ? " " : ", ") + "cable " + std::to_string(v.cable) +
            (v.upper ? " upper bound by " : " lower bound by ") + Num(v.excess_n) + " N";
  }
  return text;
}

}  // namespace cdpr::tension
