#include "tension/nu_bound.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdpr::tension {

NuBound NuMaxLowerBound(const TensionProblem& p, const CableVector& cable_length_m) {
  NuBound b;
  const double w = p.weight_per_length_n_per_m;
  if (!(w > 0) || p.required_wrench_n.size() < 3 || cable_length_m.size() != p.cable_count) return b;
  double drop_m = 0, weight_n = 0;
  for (int i = 0; i < p.cable_count; ++i) {
    if (!(p.cables[i].height_m < 0)) return b;  // B not below A: that cable may pull down at any tension
    drop_m += -p.cables[i].height_m;
    weight_n += w * cable_length_m(i);
  }
  const double denominator = p.required_wrench_n(2) + 0.5 * weight_n;
  if (!(denominator > 0)) return b;
  b.applies = true;
  b.nu_max_lower = w * drop_m / denominator;
  return b;
}

NuBound NuMaxLowerBoundOfChords(const TensionProblem& p) {
  CableVector chord(p.cable_count);
  for (int i = 0; i < p.cable_count; ++i) chord(i) = p.cables[i].chord_m;
  return NuMaxLowerBound(p, chord);
}

double NuMax(const TensionProblem& p, const CableVector& h) {
  double nu = 0;
  for (int i = 0; i < p.cable_count; ++i) {
    if (!(h(i) > 0)) return std::numeric_limits<double>::infinity();
    nu = std::max(nu, p.weight_per_length_n_per_m * p.cables[i].span_m / h(i));
  }
  return nu;
}

}  // namespace cdpr::tension
