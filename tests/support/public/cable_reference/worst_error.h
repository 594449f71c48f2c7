// The largest error relative to its bound over a sweep, and where it occurred: what the accuracy tests print
// and assert (the ratio must stay <= 1).
#pragma once

#include "cable_reference/envelope.h"

namespace cdpr::cable_reference {

struct WorstError {
  double error = 0.0;
  double ratio_to_bound = 0.0;  // error / bound, the figure that must stay <= 1
  EnvelopePoint at{};
  void Update(double e, double bound, const EnvelopePoint& p) {
    if (e / bound > ratio_to_bound) {
      ratio_to_bound = e / bound;
      error = e;
      at = p;
    }
  }
};

}  // namespace cdpr::cable_reference
