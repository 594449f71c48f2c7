#include "cable_dynamics/cable_parameters.h"

#include <cmath>
#include <sstream>

namespace cdpr::cable_dynamics {

namespace {

std::string Bad(const char* name, double value, const char* rule) {
  std::ostringstream s;
  s << name << " = " << value << ": " << rule;
  return s.str();
}

}  // namespace

std::string Validate(const CableParameters& cable) {
  if (!(std::isfinite(cable.weight_per_length_n_per_m) && cable.weight_per_length_n_per_m > 0.0)) {
    return Bad("weight_per_length_n_per_m", cable.weight_per_length_n_per_m, "must be finite and > 0");
  }
  if (!(std::isfinite(cable.axial_stiffness_n) && cable.axial_stiffness_n > 0.0)) {
    return Bad("axial_stiffness_n", cable.axial_stiffness_n, "must be finite and > 0");
  }
  if (!(std::isfinite(cable.internal_damping_n_s) && cable.internal_damping_n_s >= 0.0)) {
    return Bad("internal_damping_n_s", cable.internal_damping_n_s, "must be finite and >= 0");
  }
  if (!(std::isfinite(cable.gravity_m_per_s2) && cable.gravity_m_per_s2 > 0.0)) {
    return Bad("gravity_m_per_s2", cable.gravity_m_per_s2, "must be finite and > 0");
  }
  if (!(std::isfinite(cable.air_density_kg_per_m3) && cable.air_density_kg_per_m3 >= 0.0)) {
    return Bad("air_density_kg_per_m3", cable.air_density_kg_per_m3, "must be finite and >= 0");
  }
  if (!(std::isfinite(cable.diameter_m) && cable.diameter_m >= 0.0)) {
    return Bad("diameter_m", cable.diameter_m, "must be finite and >= 0");
  }
  if (!(std::isfinite(cable.drag_coefficient) && cable.drag_coefficient >= 0.0)) {
    return Bad("drag_coefficient", cable.drag_coefficient, "must be finite and >= 0");
  }
  return "";
}

double InternalDampingFromSegmentRatio(double damping_ratio, double segment_length_m, const CableParameters& cable) {
  const double linear_density_kg_per_m = cable.weight_per_length_n_per_m / cable.gravity_m_per_s2;
  return damping_ratio * segment_length_m * std::sqrt(cable.axial_stiffness_n * linear_density_kg_per_m);
}

}  // namespace cdpr::cable_dynamics
