#pragma once
// The particle interaction models of eq. 4-6 as free functions over (particles, neighbour list).
// Each fills an output array for particles i in [begin, end) and sums over the neighbours j whose
// kind is in `from` and that lie inside the kernel's radius.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "mpsdem/mps/kernel.hpp"
#include "mpsdem/neighbors/neighbor_list.hpp"
#include "mpsdem/particles/particle_set.hpp"

namespace mpsdem {

// Set of particle kinds, as a bit mask.
struct KindMask {
  std::uint8_t bits;
  bool has(Kind k) const { return bits & (1u << static_cast<unsigned>(k)); }
};
inline constexpr KindMask kAllKinds{0b111};
inline constexpr KindMask kFluidAndWall{0b011};
inline constexpr KindMask kFluidOnly{0b001};

struct Range {
  std::size_t begin, end;
};

// n_i = sum_j W(r_ij): number density (eq. 3 summed).
template <int D>
void number_density(const ParticleSet<D>& ps, const NeighborList& nl, const Kernel& w, Range r,
                    KindMask from, std::vector<double>& out) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = r.begin; i < r.end; ++i) {
    double s = 0.0;
    for (std::uint32_t j : nl.of(i)) {
      if (!from.has(ps.kind[j])) continue;
      s += w((ps.x[j] - ps.x[i]).norm());
    }
    out[i] = s;
  }
}

// Eq. 4: <grad phi>_i = d/n0 sum_j (phi_j + phi_i) / r_ij^2 (r_j - r_i) W(r_ij).
template <int D>
void gradient(const ParticleSet<D>& ps, const NeighborList& nl, const Kernel& w, double n0, Range r,
              KindMask from, const std::vector<double>& phi, std::vector<Vec<D>>& out) {
  const double c = D / n0;
#pragma omp parallel for schedule(static)
  for (std::size_t i = r.begin; i < r.end; ++i) {
    Vec<D> g = Vec<D>::Zero();
    for (std::uint32_t j : nl.of(i)) {
      if (!from.has(ps.kind[j])) continue;
      const Vec<D> rij = ps.x[j] - ps.x[i];
      const double d2 = rij.squaredNorm();
      const double wij = w(std::sqrt(d2));  // 0 beyond re: no branch (kernel.hpp)
      g += (phi[j] + phi[i]) / d2 * wij * rij;
    }
    out[i] = c * g;
  }
}

// Eq. 5: <div u>_i = d/n0 sum_j (u_j - u_i).(r_j - r_i) / r_ij^2 W(r_ij).
template <int D>
void divergence(const ParticleSet<D>& ps, const NeighborList& nl, const Kernel& w, double n0,
                Range r, KindMask from, const std::vector<Vec<D>>& u, std::vector<double>& out) {
  const double c = D / n0;
#pragma omp parallel for schedule(static)
  for (std::size_t i = r.begin; i < r.end; ++i) {
    double s = 0.0;
    for (std::uint32_t j : nl.of(i)) {
      if (!from.has(ps.kind[j])) continue;
      const Vec<D> rij = ps.x[j] - ps.x[i];
      const double d2 = rij.squaredNorm();
      const double wij = w(std::sqrt(d2));  // 0 beyond re: no branch (kernel.hpp)
      s += (u[j] - u[i]).dot(rij) / d2 * wij;
    }
    out[i] = c * s;
  }
}

// Eq. 6: <lap phi>_i = 2d/(n0 lambda) sum_j (phi_j - phi_i) W(r_ij); phi scalar or vector.
// Neighbours: a NeighborList or NeighborSearch::Within (anything with visit(i, f)).
template <int D, class T, class Neighbors>
void laplacian(const ParticleSet<D>& ps, const Neighbors& nbrs, const Kernel& w, double n0,
               double lambda, Range r, KindMask from, const std::vector<T>& phi,
               std::vector<T>& out) {
  const double c = 2.0 * D / (n0 * lambda);
#pragma omp parallel for schedule(static)
  for (std::size_t i = r.begin; i < r.end; ++i) {
    T s = phi[i] - phi[i];  // zero of the right type and size
    nbrs.visit(i, [&](std::uint32_t j) {
      if (!from.has(ps.kind[j])) return;
      s += (phi[j] - phi[i]) * w((ps.x[j] - ps.x[i]).norm());  // 0 beyond re: no branch
    });
    out[i] = c * s;
  }
}

}  // namespace mpsdem
