// The tests' oracle for an optimum of a tension distribution, sharing no code with the solvers: the optimality
// conditions of min phi(t) over {A t = f, lower <= v_i(t) <= upper} checked with multipliers found here by
// least squares (a convex problem's optimum is the one point where they hold), and the catenary slopes found
// here by bisection on the profile z(x) = (H / w) (cosh(mu x + c) - cosh(c)) (neither cable::Slopes nor
// check.cc's closed form).
#pragma once

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "robot/wrench.h"
#include "tension/problem.h"

namespace cdpr::tension {

// tan(beta) at B by bisection on c in z(xb; c) = zb (z increases with c: dz/dc = sinh(mu xb + c) - sinh(c) > 0).
inline long double SlopeAtBByBisection(double h, double span_m, double height_m, double w) {
  const long double mu = static_cast<long double>(w) / h;
  const auto z_b = [&](long double c) { return (std::cosh(mu * span_m + c) - std::cosh(c)) / mu; };
  long double lo = -1, hi = 1;
  while (z_b(lo) > height_m) lo *= 2;
  while (z_b(hi) < height_m) hi *= 2;
  for (int k = 0; k < 200; ++k) {
    const long double mid = 0.5L * (lo + hi);
    (z_b(mid) < height_m ? lo : hi) = mid;
  }
  return std::sinh(mu * span_m + 0.5L * (lo + hi));
}

struct OptimalityConditions {
  double equilibrium_n = 0;   // ||A t - f||
  double stationarity_n = 0;  // ||grad phi + A^T nu - mu_lower + mu_upper|| at the least-squares multipliers
  double smallest_multiplier = INFINITY;  // over the active bounds (must be >= 0; > 0 when the bound holds t)
  double largest_excess_n = -INFINITY;    // of any bound (<= tolerance)
  int at_lower = 0, at_upper = 0;
};

// A bound is taken as active within `active_n` of it. `bounded` holds the v_i(t) the bounds apply to; each
// v_i increases with t_i alone (tbx itself, or T_i(H_i)), so its bound's gradient is +-e_i up to a positive
// factor that only scales the multiplier.
inline OptimalityConditions ConditionsAt(const TensionProblem& p, const WrenchMatrix& a, const CableVector& t,
                                         const Eigen::VectorXd& gradient, const CableVector& bounded, double active_n) {
  const int m = p.cable_count, n = p.dof;
  OptimalityConditions r;
  for (int i = 0; i < m; ++i) {
    r.largest_excess_n = std::max({r.largest_excess_n, p.tension_min_n - bounded(i), bounded(i) - p.tension_max_n});
  }
  r.equilibrium_n = (a * t - p.required_wrench_n).norm();
  // Columns: A^T (the equilibrium rows' multipliers), then -e_i per cable at its lower bound, +e_i at its upper.
  Eigen::MatrixXd columns(m, n + m);
  columns.leftCols(n) = a.transpose();
  int used = n;
  for (int i = 0; i < m; ++i) {
    const bool lower = std::abs(bounded(i) - p.tension_min_n) <= active_n;
    const bool upper = std::abs(bounded(i) - p.tension_max_n) <= active_n;
    if (!lower && !upper) continue;
    columns.col(used) = Eigen::VectorXd::Zero(m);
    columns(i, used++) = lower ? -1.0 : 1.0;
    (lower ? r.at_lower : r.at_upper) += 1;
  }
  const Eigen::MatrixXd active = columns.leftCols(used);
  const Eigen::VectorXd x = active.colPivHouseholderQr().solve(-gradient);
  r.stationarity_n = (active * x + gradient).norm();
  for (int k = n; k < used; ++k) r.smallest_multiplier = std::min(r.smallest_multiplier, x(k));
  return r;
}

// The fixed point of (b) and (c): H minimises 1/2 H^T Q H, Q = I - 1 1^T / m, over {J(H) H' = f,
// T_min <= T_i(H) <= T_max} with its own slopes.
inline OptimalityConditions CatenaryFixedPointConditions(const TensionProblem& p, const CableVector& h,
                                                         double active_n) {
  const int m = p.cable_count, n = p.dof;
  WrenchMatrix j(n, m);
  CableVector tension(m);
  for (int i = 0; i < m; ++i) {
    const robot::CableGeometry& g = p.cables[i];
    const long double tan_b = SlopeAtBByBisection(h(i), g.span_m, g.height_m, p.weight_per_length_n_per_m);
    tension(i) = static_cast<double>(h(i) * std::sqrt(1.0L + tan_b * tan_b));
    j.col(i) = robot::WrenchOfForce(robot::CableForceOnPlatform(g, 1.0, -static_cast<double>(tan_b)),
                                    g.attachment_offset_m, n);
  }
  const Eigen::VectorXd qh = (h.array() - h.mean()).matrix();
  return ConditionsAt(p, j, h, qh, tension, active_n);
}

}  // namespace cdpr::tension
