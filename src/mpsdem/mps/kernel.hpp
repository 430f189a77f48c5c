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
};

}  // namespace mpsdem
