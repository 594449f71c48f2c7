// The firmware's one Clamp. A NaN x comes back NaN (callers check finiteness where it matters), which is
// why it is not std::clamp's "lo if x < lo" with the comparison order unspecified for NaN.
#pragma once

namespace cdpr::winch {

constexpr float Clamp(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }

}  // namespace cdpr::winch
