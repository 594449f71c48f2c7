// A clamped cubic spline through (t_i, y_i): twice continuously differentiable, with the first derivative
// given at both ends (0 for a motion from rest to rest). Second derivatives M_i from the tridiagonal system
//   h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (d_i - d_{i-1}),   d_i = (y_{i+1} - y_i) / h_i,
// closed by 2 h_0 M_0 + h_0 M_1 = 6 (d_0 - y'_0) and h_{n-1} M_{n-1} + 2 h_{n-1} M_n = 6 (y'_n - d_{n-1})
// (de Boor, A Practical Guide to Splines, ch. IV), solved by the Thomas algorithm (diagonally dominant).
#pragma once

#include <vector>

namespace cdpr::coordinator {

class ClampedCubicSpline {
 public:
  // `times` strictly increasing, the same size as `values`, at least 2 (the caller checks).
  void Build(const std::vector<double>& times, const std::vector<double>& values, double start_slope = 0,
             double end_slope = 0);

  // Value, first and second derivative at t, clamped to [t_0, t_n] (constant outside).
  double Value(double t) const;
  double Slope(double t) const;
  double Curvature(double t) const;

 private:
  std::size_t Interval(double t) const;

  std::vector<double> t_, y_, m_;
};

}  // namespace cdpr::coordinator
