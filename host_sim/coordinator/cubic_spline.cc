#include "coordinator/cubic_spline.h"

#include <algorithm>

namespace cdpr::coordinator {

void ClampedCubicSpline::Build(const std::vector<double>& times, const std::vector<double>& values, double start_slope,
                               double end_slope) {
  t_ = times;
  y_ = values;
  const std::size_t n = t_.size() - 1;  // intervals
  std::vector<double> h(n), d(n);
  for (std::size_t i = 0; i < n; ++i) {
    h[i] = t_[i + 1] - t_[i];
    d[i] = (y_[i + 1] - y_[i]) / h[i];
  }
  // Rows 0..n: sub a, diagonal b, super c, right-hand side r.
  std::vector<double> a(n + 1, 0), b(n + 1), c(n + 1, 0), r(n + 1);
  b[0] = 2 * h[0];
  c[0] = h[0];
  r[0] = 6 * (d[0] - start_slope);
  for (std::size_t i = 1; i < n; ++i) {
    a[i] = h[i - 1];
    b[i] = 2 * (h[i - 1] + h[i]);
    c[i] = h[i];
    r[i] = 6 * (d[i] - d[i - 1]);
  }
  a[n] = h[n - 1];
  b[n] = 2 * h[n - 1];
  r[n] = 6 * (end_slope - d[n - 1]);
  for (std::size_t i = 1; i <= n; ++i) {  // forward elimination
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    r[i] -= w * r[i - 1];
  }
  m_.assign(n + 1, 0);
  m_[n] = r[n] / b[n];
  for (std::size_t i = n; i-- > 0;) m_[i] = (r[i] - c[i] * m_[i + 1]) / b[i];
}

std::size_t ClampedCubicSpline::Interval(double t) const {
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - t_.begin());
  return std::min(k == 0 ? 0 : k - 1, t_.size() - 2);
}

double ClampedCubicSpline::Value(double t) const {
  t = std::clamp(t, t_.front(), t_.back());
  const std::size_t i = Interval(t);
  const double h = t_[i + 1] - t_[i], a = t_[i + 1] - t, b = t - t_[i];
  return m_[i] * a * a * a / (6 * h) + m_[i + 1] * b * b * b / (6 * h) + (y_[i] / h - m_[i] * h / 6) * a +
         (y_[i + 1] / h - m_[i + 1] * h / 6) * b;
}

double ClampedCubicSpline::Slope(double t) const {
  if (t <= t_.front() || t >= t_.back()) return 0;  // at rest before and after (the clamped ends are 0 here)
  const std::size_t i = Interval(t);
  const double h = t_[i + 1] - t_[i], a = t_[i + 1] - t, b = t - t_[i];
  return -m_[i] * a * a / (2 * h) + m_[i + 1] * b * b / (2 * h) + (y_[i + 1] - y_[i]) / h - (m_[i + 1] - m_[i]) * h / 6;
}

double ClampedCubicSpline::Curvature(double t) const {
  if (t < t_.front() || t > t_.back()) return 0;
  const std::size_t i = Interval(t);
  const double h = t_[i + 1] - t_[i], a = t_[i + 1] - t, b = t - t_[i];
  return (m_[i] * a + m_[i + 1] * b) / h;
}

}  // namespace cdpr::coordinator
