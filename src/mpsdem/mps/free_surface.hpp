#pragma once
// Free-surface detection: number-density threshold combined with the neighbour-asymmetry vector
// F_i = d/n0 sum_j (r_i - r_j)/|r_ij| W(r_ij) (MLParticle-SJTU style IMPS; see docs/theory.md).
// Wall and dummy particles count as neighbours, so particles along solids are not flagged.
// Wall particles without a fluid neighbour are dry and flagged too (they carry p = 0).
#include <algorithm>
#include <cmath>

#include "mpsdem/mps/operators.hpp"

namespace mpsdem {

// sum_j (r_i - r_j)/|r_ij| W(r_ij): F_i without its d/n0, pointing away from the neighbours.
template <int D>
Vec<D> asymmetry(const ParticleSet<D>& ps, const NeighborList& nl, const Kernel& w, std::size_t i) {
  Vec<D> f = Vec<D>::Zero();
  for (std::uint32_t j : nl.of(i)) {
    const Vec<D> rij = ps.x[j] - ps.x[i];
    const double d = rij.norm();
    f -= rij / d * w(d);  // 0 beyond re: no branch (kernel.hpp)
  }
  return f;
}

struct SurfaceRule {
  double n0;
  double f0;             // |F| of a particle on a flat free surface of the full lattice
  double density_ratio;  // below: surface
  double check_ratio;    // below (and above density_ratio): surface if |F| > asymmetry * f0
  double asymmetry;
};

template <int D>
void detect_free_surface(const ParticleSet<D>& ps, const NeighborList& nl, const Kernel& w,
                         const SurfaceRule& rule, Range r, std::vector<std::uint8_t>& surface) {
  const double c = D / rule.n0;
  const double f_limit = rule.asymmetry * rule.f0;
#pragma omp parallel for schedule(static)
  for (std::size_t i = r.begin; i < r.end; ++i) {
    if (ps.kind[i] == Kind::Dummy) {
      surface[i] = 0;
      continue;
    }
    if (ps.kind[i] == Kind::Wall) {
      // A wall particle with no fluid inside its support is dry: p = 0, outside the system.
      bool wet = false;
      for (std::uint32_t j : nl.of(i)) {
        if (ps.kind[j] == Kind::Fluid && (ps.x[j] - ps.x[i]).norm() < w.re) {
          wet = true;
          break;
        }
      }
      if (!wet) {
        surface[i] = 1;
        continue;
      }
    }
    const double ratio = ps.n[i] / rule.n0;
    if (ratio < rule.density_ratio) {
      surface[i] = 1;
      continue;
    }
    if (ratio >= rule.check_ratio) {
      surface[i] = 0;
      continue;
    }
    surface[i] = (c * asymmetry(ps, nl, w, i).norm() > f_limit) ? 1 : 0;
  }
}

// numerics.surface_pressure = "hydrostatic": the pressure of the fluid's free-surface particles
// (prescribed in the PPE) where the paper puts 0. The surface lies half a spacing out along the
// outward normal, the direction away from the neighbours (the asymmetry vector above): p is the
// hydrostatic extrapolation to it, without tension, p = max(0, -rho (l0/2) g.n).
template <int D>
void prescribe_surface_pressure(ParticleSet<D>& ps, const NeighborList& near, const Kernel& w, double density,
                                const Vec<D>& gravity, double half_spacing) {
  const std::size_t n = ps.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = ps.fluid_begin; i < n; ++i) {
    if (!ps.surface[i]) continue;
    const Vec<D> out = asymmetry(ps, near, w, i);
    const double len = out.norm();
    ps.p[i] = len > 0.0 ? std::max(0.0, -density * half_spacing * gravity.dot(out) / len) : 0.0;
  }
}

}  // namespace mpsdem
