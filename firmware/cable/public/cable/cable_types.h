// Inputs of the cable model: one cable in its vertical plane, exit point A at the origin, attachment B at
// (span, height), z up. Units are SI and spelled in the names.
#pragma once

namespace cdpr::cable {

template <typename T>
struct CableProperties {
  T weight_per_length_n_per_m;  // w = linear density * g
  T axial_stiffness_n;          // EA0 = Young's modulus * cross-section
};

template <typename T>
struct PlaneEndpoint {
  T span_m;    // xb > 0, horizontal distance from A to B
  T height_m;  // zb, B above A when positive
};

// Order of the unstrained-length series (31) of papers/000 in R = tbx cosh(.) / EA0.
enum class SeriesOrder : int {
  kMassOnly = 1,        // R^1: mass, no elasticity (Kozak's length)
  kMassAndElastic = 2,  // R^2: "Simplified R2" of papers/000
  kThirdOrder = 3,      // R^3: the full expression (31)
};

}  // namespace cdpr::cable
