#include "mpsdem/mps/lattice_constants.hpp"

#include <algorithm>
#include <cmath>

#include "mpsdem/core/vec.hpp"
#include "mpsdem/mps/kernel.hpp"

namespace mpsdem {

HexagonalSpacing hexagonal_spacing(double l0) {
  const double along = l0 * std::sqrt(2.0 / std::sqrt(3.0));
  return {along, along * std::sqrt(3.0) / 2.0};
}

double fcc_step(double l0) { return l0 * std::cbrt(4.0) / 2.0; }

template <int D>
LatticeConstants lattice_constants(double l0, double re, FluidArrangement arrangement, const Vec<D>& fcc_steps) {
  const Kernel w{re};
  const bool hexagonal = arrangement == FluidArrangement::Hexagonal;
  const bool fcc = arrangement == FluidArrangement::Fcc;
  const Vec<D> step = !fcc ? Vec<D>::Constant(l0) : fcc_steps.isZero() ? Vec<D>::Constant(fcc_step(l0)) : fcc_steps;
  const int m = static_cast<int>(std::ceil(re / std::min(l0, step.minCoeff()))) + 1;
  double sum_w = 0.0, sum_wr2 = 0.0;
  Vec<D> f_half = Vec<D>::Zero();
  const HexagonalSpacing hex = hexagonal_spacing(l0);
  IVec<D> k = IVec<D>::Constant(-m);
  while (true) {
    Vec<D> r = k.template cast<double>().cwiseProduct(step);
    if (hexagonal) {  // column k[0] of row k[D-1], odd rows offset by half a spacing
      r[0] = hex.along * (k[0] + 0.5 * (std::abs(k[D - 1]) % 2));
      r[D - 1] = hex.between * k[D - 1];
    }
    const double d = r.norm();
    const bool node = !fcc || k.sum() % 2 == 0;
    if (node && d > 0.0 && d < re) {
      const double wi = w(d);
      sum_w += wi;
      sum_wr2 += wi * d * d;
      // Half space below a flat surface (last coordinate <= 0): asymmetry of the neighbourhood.
      if (k[D - 1] <= 0) f_half += -r / d * wi;
    }
    int dd = 0;
    while (dd < D && ++k[dd] > m) {
      k[dd] = -m;
      ++dd;
    }
    if (dd == D) break;
  }
  LatticeConstants c;
  c.n0 = sum_w;
  c.lambda = sum_wr2 / sum_w;
  c.f0 = D / sum_w * f_half.norm();
  return c;
}

template LatticeConstants lattice_constants<2>(double, double, FluidArrangement, const Vec<2>&);
template LatticeConstants lattice_constants<3>(double, double, FluidArrangement, const Vec<3>&);

}  // namespace mpsdem
