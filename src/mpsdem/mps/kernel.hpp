#pragma once
// Weight function of eq. 3 (Zhang & Wan 2014): finite at r = 0, zero at and beyond re.
#include <cmath>

namespace mpsdem {

struct Kernel {
  double re;  // influence radius [m]
  // Written without a branch (the formula is <= 0 from re on): neighbour loops over a disordered
  // arrangement otherwise mispredict whether each candidate lies inside re.
  double operator()(double r) const {
    const double w = re / (0.85 * r + 0.15 * re) - 1.0;
    return 0.5 * (w + std::abs(w));  // max(w, 0), exactly, where g++ would still branch
  }
  // The weight's integral over its ball (disc in 2D), in closed form: with u = r / re, a = 0.85,
  // b = 0.15, re^D S_D times int_0^1 (u^(D-1) / (a u + b) - u^(D-1)) du. Divided by the volume per
  // particle it is the mean of sum_j w(|x - x_j|) over space in a lattice-filled region.
  template <int D>
  double integral() const {
    constexpr double a = 0.85, b = 0.15;
    const double log_term = std::log((a + b) / b);
    if constexpr (D == 2) return 2.0 * M_PI * re * re * (1.0 / a - b / (a * a) * log_term - 0.5);
    return 4.0 * M_PI * re * re * re * (0.5 / a - b / (a * a) + b * b / (a * a * a) * log_term - 1.0 / 3.0);
  }
};

}  // namespace mpsdem
