// Test support: the point of the exact elastic catenary at unstrained arc length s from end A (Irvine,
// Cable Structures, 1981, (2.7)), from its end forces as catenary::SolveForward returns them; x along the
// span, z up, A at the origin.
#pragma once

#include <Eigen/Dense>
#include <cmath>

#include "catenary/catenary.h"

namespace cdpr::cable_dynamics::testing {

inline Eigen::Vector2d ExactCatenaryPoint(const catenary::CatenarySolution<double>& e, double weight_per_length_n_per_m,
                                          double axial_stiffness_n, double s) {
  const double h = e.horizontal_force_n, va = e.vertical_force_a_n, w = weight_per_length_n_per_m;
  const double x = h * s / axial_stiffness_n + h / w * (std::asinh((va + w * s) / h) - std::asinh(va / h));
  const double z = (va * s + 0.5 * w * s * s) / axial_stiffness_n + (std::hypot(h, va + w * s) - std::hypot(h, va)) / w;
  return {x, z};
}

}  // namespace cdpr::cable_dynamics::testing
