// Test support: the first harmonic of a uniformly sampled signal at a known frequency, and the frequency of
// a free vibration's strongest spectral peak in a band (Hann-windowed Fourier sum, maximised over f).
#pragma once

#include <cmath>
#include <complex>
#include <vector>

namespace cdpr::cable_dynamics::testing {

// The complex amplitude c of y ~ mean + Re(c exp(i 2 pi f t)) over samples [first, end): whole periods give
// an exact projection of that harmonic, free of the mean and of the other harmonics.
inline std::complex<double> Harmonic(const std::vector<double>& t, const std::vector<double>& y, double f,
                                     size_t first) {
  double mean = 0.0;
  for (size_t k = first; k < y.size(); ++k) mean += y[k];
  mean /= static_cast<double>(y.size() - first);
  std::complex<double> sum = 0.0;
  for (size_t k = first; k < y.size(); ++k)
    sum += (y[k] - mean) * std::exp(std::complex<double>(0.0, -2.0 * M_PI * f * t[k]));
  return 2.0 * sum / static_cast<double>(y.size() - first);
}

inline double WindowedMagnitude(const std::vector<double>& t, const std::vector<double>& y, double f, size_t first) {
  double mean = 0.0;
  for (size_t k = first; k < y.size(); ++k) mean += y[k];
  mean /= static_cast<double>(y.size() - first);
  const double n = static_cast<double>(y.size() - first);
  std::complex<double> sum = 0.0;
  for (size_t k = first; k < y.size(); ++k) {
    const double hann = 0.5 - 0.5 * std::cos(2.0 * M_PI * static_cast<double>(k - first) / (n - 1.0));
    sum += hann * (y[k] - mean) * std::exp(std::complex<double>(0.0, -2.0 * M_PI * f * t[k]));
  }
  return std::abs(sum);
}

// The frequency of the largest windowed-spectrum peak in [low_hz, high_hz]: a grid of 2000 points, then
// golden-section refinement to 1e-6 of the band around the best grid point.
inline double PeakFrequency(const std::vector<double>& t, const std::vector<double>& y, double low_hz, double high_hz,
                            size_t first) {
  const int grid = 2000;
  double best_f = low_hz, best = -1.0;
  for (int k = 0; k <= grid; ++k) {
    const double f = low_hz + (high_hz - low_hz) * k / grid;
    const double m = WindowedMagnitude(t, y, f, first);
    if (m > best) {
      best = m;
      best_f = f;
    }
  }
  double a = best_f - (high_hz - low_hz) / grid, b = best_f + (high_hz - low_hz) / grid;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  while (b - a > 1e-6 * (high_hz - low_hz)) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (WindowedMagnitude(t, y, c, first) > WindowedMagnitude(t, y, d, first)) {
      b = d;
    } else {
      a = c;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace cdpr::cable_dynamics::testing
