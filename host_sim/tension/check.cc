#include "tension/check.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cable/catenary.h"
#include "robot/wrench.h"

namespace cdpr::tension {
namespace {
constexpr double kBoundToleranceN = 1e-6;

struct EndSlopes {
  long double tan_a = 0, tan_b = 0;  // dz/dx at A (leaving towards B) and at B
};

// The inextensible catenary through A = (0, 0) and B = (xb, zb) with horizontal force H, weight w per length:
// z(x) = (H / w) (cosh(mu x + c) - cosh(c)), mu = w / H (papers/000 (17), papers/001 (2)). z(xb) = zb gives
// sinh(c + d) = q := (zb / xb) d / sinh(d) with d = mu xb / 2, and the end slopes sinh(c), sinh(c + 2d) are
// q cosh(d) -+ sqrt(1 + q^2) sinh(d). Written out here in long double with the C library's hyperbolic
// functions on purpose, not cable::Slopes (the sag-term series the solvers (b), (c) use), so that an error in
// those shows in the check instead of being repeated by it. false where H <= 0 or the result is not finite.
bool InextensibleEndSlopes(double h, double span_m, double height_m, double w, EndSlopes* out) {
  if (!(h > 0) || !std::isfinite(h)) return false;
  const long double d = 0.5L * w * span_m / h;
  const long double q = d > 0 ? (static_cast<long double>(height_m) / span_m) * d / std::sinh(d)
                              : static_cast<long double>(height_m) / span_m;
  const long double along = q * std::cosh(d);
  const long double across = std::sqrt(1.0L + q * q) * std::sinh(d);
  out->tan_a = along - across;
  out->tan_b = along + across;
  return std::isfinite(out->tan_a) && std::isfinite(out->tan_b);
}

}  // namespace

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
      EndSlopes s;
      if (InextensibleEndSlopes(h(i), g.span_m, g.height_m, p.weight_per_length_n_per_m, &s)) {
        tbz = static_cast<double>(h(i) * s.tan_b);
        bounded = static_cast<double>(h(i) * std::sqrt(1.0L + s.tan_b * s.tan_b));
        double max_tension = 0;
        // Unstrained length of the inextensible catenary: the arc length, w L0 = tbz_b - tbz_a.
        const double weight = static_cast<double>(h(i) * (s.tan_b - s.tan_a));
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
  return c.force_residual_n <= force_tolerance_n && c.moment_residual_n_m <= force_tolerance_n && c.violated_count == 0;
}

}  // namespace cdpr::tension
