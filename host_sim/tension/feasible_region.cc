#include "feasible_region.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdpr::tension {
namespace {

struct Polygon {
  int count = 0;
  std::array<Eigen::Vector2d, kMaxPolygonVertices> v;
};

// Sutherland-Hodgman against one half-plane a . l <= b (the polygon stays convex and counter-clockwise).
void Clip(const Eigen::Vector2d& a, double b, const Polygon& in, Polygon* out) {
  out->count = 0;
  for (int i = 0; i < in.count; ++i) {
    const Eigen::Vector2d& p = in.v[static_cast<std::size_t>(i)];
    const Eigen::Vector2d& q = in.v[static_cast<std::size_t>((i + 1) % in.count)];
    const double dp = a.dot(p) - b;
    const double dq = a.dot(q) - b;
    if (dp <= 0) out->v[static_cast<std::size_t>(out->count++)] = p;
    if ((dp <= 0) != (dq <= 0)) {
      out->v[static_cast<std::size_t>(out->count++)] = p + (dp / (dp - dq)) * (q - p);
    }
  }
}

bool WithinBounds(const NullSpaceForm& form, const CableVector& lower, const CableVector& upper,
                  const Eigen::Vector2d& lambda) {
  const CableVector t = PointOf(form, lambda);
  for (int i = 0; i < t.size(); ++i) {
    if (t(i) < lower(i) - kBoundSlackN || t(i) > upper(i) + kBoundSlackN) return false;
  }
  return true;
}

// Largest excess of the bounds at t (<= 0 when inside).
double LargestExcess(const CableVector& t, const CableVector& lower, const CableVector& upper) {
  double excess = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < t.size(); ++i) excess = std::max({excess, lower(i) - t(i), t(i) - upper(i)});
  return excess;
}

}  // namespace

CableVector PointOf(const NullSpaceForm& form, const Eigen::Vector2d& lambda) {
  CableVector t = form.particular;
  for (int j = 0; j < form.redundancy; ++j) t += lambda(j) * form.basis.col(j);
  return t;
}

Status BuildFeasibleRegion(const NullSpaceForm& form, const CableVector& lower, const CableVector& upper,
                           double relax_n, FeasibleRegion* out) {
  const int k = form.redundancy;
  const int m = static_cast<int>(form.particular.size());
  if (k > 2) return Status::kUnsupportedRedundancy;
  out->dimension = k;
  out->empty = true;
  const CableVector lo = lower.array() - relax_n;
  const CableVector hi = upper.array() + relax_n;
  if (k == 0) {
    out->empty = !WithinBounds(form, lo, hi, Eigen::Vector2d::Zero());
    return Status::kOk;
  }
  if (k == 1) {
    double l = -std::numeric_limits<double>::infinity(), h = std::numeric_limits<double>::infinity();
    for (int i = 0; i < m; ++i) {
      const double a = form.basis(i, 0);
      const double p = form.particular(i);
      if (a == 0) {
        if (p < lo(i) - kBoundSlackN || p > hi(i) + kBoundSlackN) return Status::kOk;
        continue;
      }
      const double e1 = (lo(i) - p) / a, e2 = (hi(i) - p) / a;
      l = std::max(l, std::min(e1, e2));
      h = std::min(h, std::max(e1, e2));
    }
    out->interval_lo = l;
    out->interval_hi = h;
    out->empty = !(l <= h);
    return Status::kOk;
  }
  // Every feasible lambda has ||lambda|| = ||t - particular|| <= radius (orthonormal basis), so the square of
  // half-side `radius` contains the polygon and clipping it by the 2m half-planes gives the polygon exactly.
  double radius2 = 0;
  for (int i = 0; i < m; ++i) {
    const double p = form.particular(i);
    radius2 += std::max((hi(i) - p) * (hi(i) - p), (p - lo(i)) * (p - lo(i)));
  }
  const double radius = std::sqrt(radius2) + 1.0;
  Polygon a, b;
  a.count = 4;
  a.v[0] = {-radius, -radius};
  a.v[1] = {radius, -radius};
  a.v[2] = {radius, radius};
  a.v[3] = {-radius, radius};
  Polygon* current = &a;
  Polygon* next = &b;
  for (int i = 0; i < m && current->count > 0; ++i) {
    const Eigen::Vector2d row = form.basis.row(i).transpose();
    const double p = form.particular(i);
    Clip(row, hi(i) - p, *current, next);  // p + row . l <= hi
    std::swap(current, next);
    Clip(-row, p - lo(i), *current, next);  // p + row . l >= lo
    std::swap(current, next);
  }
  // A vertex on several bounding lines at once comes out of the clips repeated; keep one copy.
  const double same = 1e-12 * radius;
  out->vertex_count = 0;
  for (int i = 0; i < current->count; ++i) {
    const Eigen::Vector2d& v = current->v[static_cast<std::size_t>(i)];
    if (out->vertex_count > 0 && (v - out->vertices[static_cast<std::size_t>(out->vertex_count - 1)]).norm() <= same) {
      continue;
    }
    out->vertices[static_cast<std::size_t>(out->vertex_count++)] = v;
  }
  while (out->vertex_count > 1 &&
         (out->vertices[static_cast<std::size_t>(out->vertex_count - 1)] - out->vertices[0]).norm() <= same) {
    --out->vertex_count;
  }
  out->empty = out->vertex_count == 0;
  return Status::kOk;
}

Eigen::Vector2d RegionCentroid(const FeasibleRegion& region) {
  if (region.dimension == 0) return Eigen::Vector2d::Zero();
  if (region.dimension == 1) return {0.5 * (region.interval_lo + region.interval_hi), 0};
  // Triangle fan about the first vertex (shifting the origin there keeps the products small).
  const Eigen::Vector2d& o = region.vertices[0];
  double area2 = 0;
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  Eigen::Vector2d mean = o;
  for (int i = 1; i < region.vertex_count; ++i) {
    mean += region.vertices[static_cast<std::size_t>(i)];
    if (i + 1 >= region.vertex_count) continue;
    const Eigen::Vector2d p = region.vertices[static_cast<std::size_t>(i)] - o;
    const Eigen::Vector2d q = region.vertices[static_cast<std::size_t>(i) + 1] - o;
    const double cross = p.x() * q.y() - p.y() * q.x();
    area2 += cross;
    weighted += cross * (p + q) / 3.0;
  }
  mean /= region.vertex_count;
  // A polygon thinner than rounding (the bounds nearly pinch it to a segment or a point) has no usable area.
  double extent = 0;
  for (int i = 0; i < region.vertex_count; ++i) {
    extent = std::max(extent, (region.vertices[static_cast<std::size_t>(i)] - o).norm());
  }
  if (!(std::abs(area2) > 1e-12 * extent * extent)) return mean;
  return o + weighted / area2;
}

Eigen::Vector2d MinimizeQuadraticOnRegion(const FeasibleRegion& region, const NullSpaceForm& form,
                                          const CableVector& lower, const CableVector& upper,
                                          const Eigen::Matrix2d& g_matrix, const Eigen::Vector2d& g_vector) {
  if (region.dimension == 0) return Eigen::Vector2d::Zero();
  if (region.dimension == 1) {
    const double free_min = -g_vector(0) / g_matrix(0, 0);
    return {std::clamp(free_min, region.interval_lo, region.interval_hi), 0};
  }
  Eigen::Vector2d free_min = -g_matrix.ldlt().solve(g_vector);  // not const: returned by move
  if (WithinBounds(form, lower, upper, free_min)) return free_min;
  // Outside: a convex quadratic's minimum over a convex polygon lies on its boundary; take the best edge.
  const auto value = [&](const Eigen::Vector2d& l) { return 0.5 * l.dot(g_matrix * l) + g_vector.dot(l); };
  Eigen::Vector2d best = region.vertices[0];
  double best_value = value(best);
  for (int i = 0; i < region.vertex_count; ++i) {
    const Eigen::Vector2d& p = region.vertices[static_cast<std::size_t>(i)];
    const Eigen::Vector2d d = region.vertices[static_cast<std::size_t>((i + 1) % region.vertex_count)] - p;
    const double curvature = d.dot(g_matrix * d);
    double s = curvature > 0 ? -(g_matrix * p + g_vector).dot(d) / curvature : 0.0;
    s = std::clamp(s, 0.0, 1.0);
    const Eigen::Vector2d candidate = p + s * d;
    const double v = value(candidate);
    if (v < best_value) {
      best_value = v;
      best = candidate;
    }
  }
  return best;
}

void FindLeastViolation(const NullSpaceForm& form, const CableVector& lower, const CableVector& upper,
                        Distribution* out) {
  // The particular solution violates the bounds by at most t_hi, so widening by t_hi is feasible.
  double t_lo = 0;
  double t_hi = std::max(LargestExcess(form.particular, lower, upper), 0.0) + kBoundSlackN;
  FeasibleRegion region;
  Eigen::Vector2d lambda = Eigen::Vector2d::Zero();
  if (form.redundancy > 0) {
    for (int iteration = 0; iteration < 200 && t_hi - t_lo > 1e-9 * (1.0 + t_hi); ++iteration) {
      const double t = 0.5 * (t_lo + t_hi);
      const bool built = BuildFeasibleRegion(form, lower, upper, t, &region) == Status::kOk;
      (built && !region.empty ? t_hi : t_lo) = t;
    }
    if (BuildFeasibleRegion(form, lower, upper, t_hi, &region) == Status::kOk && !region.empty) {
      lambda = RegionCentroid(region);
    }
  }
  WriteLeastViolation(PointOf(form, lambda), lower, upper, out);
}

void WriteLeastViolation(const CableVector& t, const CableVector& lower, const CableVector& upper, Distribution* out) {
  out->horizontal_force_n = t;
  out->violated_count = 0;
  for (int i = 0; i < t.size(); ++i) {
    const double below = lower(i) - t(i);
    const double above = t(i) - upper(i);
    if (below > kBoundSlackN) out->violated[static_cast<std::size_t>(out->violated_count++)] = {i, false, below};
    if (above > kBoundSlackN) out->violated[static_cast<std::size_t>(out->violated_count++)] = {i, true, above};
  }
}

}  // namespace cdpr::tension
