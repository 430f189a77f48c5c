#include "mpsdem/mps/wall_guard.hpp"

#include <algorithm>
#include <cmath>

namespace mpsdem {

template <int D>
std::size_t keep_fluid_off_walls(ParticleSet<D>& ps, const NeighborList& near, double spacing,
                                 std::vector<std::size_t>* by_solid) {
  if (by_solid) {
    std::int32_t last_body = kNoBody;
    for (std::size_t j = 0; j < ps.fluid_begin; ++j) last_body = std::max(last_body, ps.body[j]);
    by_solid->assign(static_cast<std::size_t>(last_body + 2), 0);  // kNoBody = -1: [0] the fixed walls
  }
  const double half = 0.5 * spacing;
  // Across the normal, a wall particle's cell reaches half a spacing per tangent axis.
  const double cell = half * std::sqrt(static_cast<double>(D - 1));
  std::size_t moved = 0;
#pragma omp parallel for schedule(static) reduction(+ : moved)
  for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
    std::int64_t nearest = -1;
    double best = spacing * spacing;
    for (std::uint32_t j : near.of(i)) {
      if (ps.kind[j] == Kind::Fluid) continue;
      const double d2 = (ps.x[j] - ps.x[i]).squaredNorm();
      if (d2 < best) best = d2, nearest = j;
    }
    if (nearest < 0) continue;
    const std::int64_t w = ps.kind[nearest] == Kind::Wall ? nearest : ps.mirror[nearest];
    if (w < 0) continue;
    const Vec<D>& n = ps.normal[w];
    const Vec<D> d = ps.x[i] - ps.x[w];
    const double s = d.dot(n);
    // Only a centre past the wall particles' layer: between it and the drawn surface the
    // pressure equation still acts (the wall particle and the fluid particle overlap and repel).
    if (s >= 0.0 || (d - s * n).norm() > cell) continue;
    ps.x[i] += (half - s) * n;
    const double into = (ps.v[i] - ps.v[w]).dot(n);
    if (into < 0.0) ps.v[i] -= into * n;
    ++moved;
    ++ps.put_back[i];
#pragma omp atomic
    ++ps.put_back[w];
    if (by_solid) {
#pragma omp atomic
      ++(*by_solid)[static_cast<std::size_t>(ps.body[w] + 1)];
    }
  }
  return moved;
}

template std::size_t keep_fluid_off_walls<2>(ParticleSet<2>&, const NeighborList&, double, std::vector<std::size_t>*);
template std::size_t keep_fluid_off_walls<3>(ParticleSet<3>&, const NeighborList&, double, std::vector<std::size_t>*);

}  // namespace mpsdem
