// The physical inputs of one lumped-mass cable: weight, axial stiffness EA0, Kelvin-Voigt internal damping,
// gravity and aerodynamic drag. SI units, spelled in the names; z is up.
#pragma once

#include <string>

namespace cdpr::cable_dynamics {

struct CableParameters {
  double weight_per_length_n_per_m = 0.0;  // w = linear density * gravity (unstrained length)
  double axial_stiffness_n = 0.0;          // EA0
  // Kelvin-Voigt: a taut segment's tension is EA0 * strain + internal_damping_n_s * d(strain)/dt.
  double internal_damping_n_s = 0.0;
  double gravity_m_per_s2 = 9.81;
  double air_density_kg_per_m3 = 1.2;
  double diameter_m = 0.0;        // the drag's reference width; 0 turns the drag off
  double drag_coefficient = 0.0;  // normal to the segment; the axial drag of a smooth wire is neglected
};

// "" when every value is usable, else a message naming the first bad value.
std::string Validate(const CableParameters& cable);

// The Kelvin-Voigt coefficient that gives one segment of length segment_length_m the axial damping ratio
// damping_ratio, in MoorDyn's convention (its negative BA input): c = ratio * l * sqrt(EA0 * linear density).
// It depends on the segment length, so a ratio is tied to the mesh it was stated for.
double InternalDampingFromSegmentRatio(double damping_ratio, double segment_length_m, const CableParameters& cable);

}  // namespace cdpr::cable_dynamics
