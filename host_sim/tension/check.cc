#include "tension/check.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cable/catenary.h"
#include "robot/wrench.h"

namespace cdpr::tension {
namespace {
constexpr double kBoundToleranceN = 1e-6;
}

DistributionCheck CheckDistribution(const TensionProblem& p, CableModel model, const CableVector& h) {
  DistributionCheck c;
  Wrench total = -p.required_wrench_n;
  c.largest_bound_excess_n = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < p.cable_count; ++i) {
    const robot::CableGeometry& g = p.cables[i];
    const cable::PlaneEndpoint<double> end{g.span_m, g.height_m};
    double tbz = 0;
    double bounded = h(i);
    if (model == CableModel::kLinearized) {
      if (cable::LinearizedVerticalForce(h(i), end, p.weight_per_length_n_per_m, &tbz) != cable::Status::kOk) {
        tbz = std::numeric_limits<double>::infinity();
      }
    } else {
      cable::EndSlopes<double> s;
      if (cable::Slopes(h(i), end, p.weight_per_length_n_per_m, &s) == cable::Status::kOk) {
        tbz = h(i) * s.tan_beta_b;
        bounded = std::hypot(h(i), tbz);
        double max_tension = 0;
        // Unstrained length of the inextensible catenary: the arc length, w L0 = tbz_b - tbz_a.
        const double weight = h(i) * (s.tan_beta_b - s.tan_beta_a);
        if (cable::MaximumTension(h(i), tbz, weight / p.weight_per_length_n_per_m, p.weight_per_length_n_per_m,
                                  &max_tension) == cable::Status::kOk) {
          c.max_tension_n = std::max(c.max_tension_n, max_tension);
        }
      } else {
        tbz = std::numeric_limits<double>::infinity();
      }
    }
    total += robot::WrenchOfForce(robot::CableForceOnPlatform(g, h(i), -tbz), g.attachment_offset_m, p.dof);
    const double excess = std::max(p.tension_min_n - bounded, bounded - p.tension_max_n);
    c.largest_bound_excess_n = std::max(c.largest_bound_excess_n, std::isnan(excess) ? INFINITY : excess);
    if (!(excess <= kBoundToleranceN)) ++c.violated_count;
  }
  c.force_residual_n = total.head<3>().norm();
  c.moment_residual_n_m = p.dof == 6 ? total.tail<3>().norm() : 0.0;
  if (!std::isfinite(c.force_residual_n)) c.force_residual_n = std::numeric_limits<double>::infinity();
  if (!std::isfinite(c.moment_residual_n_m)) c.moment_residual_n_m = std::numeric_limits<double>::infinity();
  return c;
}

bool Passes(const DistributionCheck& c, double force_tolerance_n) {
  return c.force_residual_n <= force_tolerance_n && c.moment_residual_n_m <= force_tolerance_n &&
         c.violated_count == 0;
}

}  // namespace cdpr::tension
