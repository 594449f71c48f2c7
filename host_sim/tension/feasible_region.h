// The feasible set of the bounds lower <= particular + basis lambda <= upper in the null-space coordinates
// lambda, for redundancy k = 0 (a point), 1 (an interval) and 2 (a convex polygon, the 2m half-planes
// clipped out of a box that provably contains it: the polygon of Lamaury & Gouttefarde, papers/000 ref. [20]).
// Objectives on it: the centroid, the minimum of a convex quadratic, and the least-violating point when
// it is empty.
#pragma once

#include <Eigen/Core>
#include <array>

#include "null_space.h"
#include "tension/problem.h"

namespace cdpr::tension {

// Absolute slack (N) when testing a point against a bound: rounding of p + N lambda at forces of 1e4 N.
inline constexpr double kBoundSlackN = 1e-9;

inline constexpr int kMaxPolygonVertices = 4 + 2 * kMaxCables;  // the box, plus at most one per clip

struct FeasibleRegion {
  int dimension = 0;  // k
  bool empty = true;
  double interval_lo = 0, interval_hi = 0;  // k = 1
  int vertex_count = 0;                     // k = 2, counter-clockwise
  std::array<Eigen::Vector2d, kMaxPolygonVertices> vertices;
};

// Bounds widened by `relax_n` on each side (0 for the true set). kUnsupportedRedundancy for k > 2.
Status BuildFeasibleRegion(const NullSpaceForm& form, const CableVector& lower, const CableVector& upper,
                           double relax_n, FeasibleRegion* out);

// Area centroid of the polygon (mean of the vertices if it has no area), midpoint of the interval.
Eigen::Vector2d RegionCentroid(const FeasibleRegion& region);

// argmin 1/2 l^T G l + g^T l over a non-empty region; G (k x k, top-left of the 2 x 2) positive definite.
Eigen::Vector2d MinimizeQuadraticOnRegion(const FeasibleRegion& region, const NullSpaceForm& form,
                                          const CableVector& lower, const CableVector& upper,
                                          const Eigen::Matrix2d& g_matrix, const Eigen::Vector2d& g_vector);

// When the region is empty: the smallest widening t* of all bounds that makes it non-empty (bisection on
// the clipped polygon), the centroid there (the point whose largest bound excess is minimal), and the bounds
// that point violates, written into `out` (violated, violated_count, horizontal_force_n). For k <= 2
// (bounded_qp.h's FindLeastViolationOnBounds beyond).
void FindLeastViolation(const NullSpaceForm& form, const CableVector& lower, const CableVector& upper,
                        Distribution* out);

// The least-violating point `t` and the bounds it breaks by more than kBoundSlackN, into `out`.
void WriteLeastViolation(const CableVector& t, const CableVector& lower, const CableVector& upper, Distribution* out);

// particular + basis lambda.
CableVector PointOf(const NullSpaceForm& form, const Eigen::Vector2d& lambda);

}  // namespace cdpr::tension
