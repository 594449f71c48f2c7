// Finite-ness without <cmath> (std::isfinite is not constexpr in C++17 and drags in errno handling).
#pragma once

namespace cdpr::hal {

// x - x is 0 for every finite x and NaN for NaN and both infinities.
constexpr bool IsFinite(float x) { return x - x == 0.0f; }

}  // namespace cdpr::hal
