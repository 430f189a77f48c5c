#pragma once
// The heights of the harmonics of a periodic signal, by a linear least-squares fit of
// y(t) = c + sum_n (a_n cos(n w t) + b_n sin(n w t)), n = 1..harmonics, over whole periods of
// samples: each harmonic's wave height 2 hypot(a_n, b_n). Linear wave theory's height is the first
// harmonic's; a period's highest and lowest samples ride on a gauge's noise, the fit does not.
// tools/mpsdem_metrics.py's harmonic_heights is the same fit.
#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace mpsdem::testing {

struct HarmonicHeights {
  std::vector<double> heights;  // n = 1..harmonics
  double mean = 0.0;            // c
  double rms_residual = 0.0;
};

inline HarmonicHeights harmonic_heights(const std::vector<double>& t, const std::vector<double>& y, double period,
                                        int harmonics = 3) {
  const Eigen::Index n = static_cast<Eigen::Index>(t.size()), m = 2 * harmonics + 1;
  if (n < m + 1 || y.size() != t.size())
    throw std::invalid_argument("harmonic_heights: need at least 2 harmonics + 2 samples of t and y");
  const double w = 2.0 * M_PI / period;
  Eigen::MatrixXd x(n, m);
  for (Eigen::Index i = 0; i < n; ++i) {
    x(i, 0) = 1.0;
    for (int k = 1; k <= harmonics; ++k) {
      x(i, 2 * k - 1) = std::cos(k * w * t[i]);
      x(i, 2 * k) = std::sin(k * w * t[i]);
    }
  }
  const Eigen::Map<const Eigen::VectorXd> yv(y.data(), n);
  const Eigen::VectorXd c = x.colPivHouseholderQr().solve(yv);
  HarmonicHeights out;
  for (int k = 1; k <= harmonics; ++k) out.heights.push_back(2.0 * std::hypot(c(2 * k - 1), c(2 * k)));
  out.mean = c(0);
  out.rms_residual = std::sqrt((yv - x * c).squaredNorm() / static_cast<double>(n));
  return out;
}

}  // namespace mpsdem::testing
