#include "mpsdem/mps/contact_film.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <map>

namespace mpsdem {

template <int D>
ContactFilmStats apply_contact_film(ParticleSet<D>& ps, const typename NeighborSearch<D>::Within& nbrs,
                                    double contact_radius,
                                    double density, const Vec<D>& gravity, double half_spacing) {
  ContactFilmStats stats;
  const std::size_t solids = ps.fluid_begin;
  std::fill(ps.film.begin(), ps.film.end(), 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < solids; ++i) {
    if (ps.kind[i] != Kind::Wall) continue;
    bool touching = false;
    nbrs.visit(i, [&](std::uint32_t j) {
      touching = touching || (j < solids && ps.body[j] != ps.body[i] && (ps.x[j] - ps.x[i]).norm() < contact_radius);
    });
    ps.film[i] = touching;
  }
  // Wet wall particles of each solid: in the pressure equation at this step, with their last
  // solved pressure.
  std::map<std::int32_t, std::vector<std::uint32_t>> wet;
  bool any = false;
  for (std::size_t i = 0; i < solids; ++i) {
    if (ps.film[i]) any = true;
    if (ps.kind[i] == Kind::Wall && !ps.film[i] && !ps.surface[i]) wet[ps.body[i]].push_back(static_cast<std::uint32_t>(i));
  }
  if (!any) return stats;
  constexpr int kNearest = 4;
  for (std::size_t i = 0; i < solids; ++i) {
    if (!ps.film[i]) continue;
    auto it = wet.find(ps.body[i]);
    if (it == wet.end() || it->second.empty()) {
      ps.film[i] = 0;  // a dry solid: no film, p = 0
      ps.surface[i] = 1;
      ps.p[i] = 0.0;
      continue;
    }
    std::array<std::pair<double, std::uint32_t>, kNearest> best;
    best.fill({std::numeric_limits<double>::max(), 0});
    for (std::uint32_t k : it->second) {
      const double d2 = (ps.x[k] - ps.x[i]).squaredNorm();
      if (d2 < best.back().first) {
        best.back() = {d2, k};
        std::sort(best.begin(), best.end());
      }
    }
    double sw = 0.0, swp = 0.0;
    for (const auto& [d2, k] : best) {
      if (d2 == std::numeric_limits<double>::max()) continue;
      const double w = 1.0 / std::max(d2, 1e-30);
      sw += w;
      // A wall particle's pressure is that of the solid's surface half a spacing out along its
      // normal: extrapolate between those surface points.
      const Vec<D> si = ps.x[i] + half_spacing * ps.normal[i];
      const Vec<D> sk = ps.x[k] + half_spacing * ps.normal[k];
      swp += w * (ps.p[k] + density * gravity.dot(si - sk));
    }
    ps.p[i] = std::max(0.0, swp / sw);
    ps.surface[i] = 0;
    ++stats.film;
  }
  return stats;
}

template ContactFilmStats apply_contact_film<2>(ParticleSet<2>&, const NeighborSearch<2>::Within&, double, double, const Vec<2>&, double);
template ContactFilmStats apply_contact_film<3>(ParticleSet<3>&, const NeighborSearch<3>::Within&, double, double, const Vec<3>&, double);

}  // namespace mpsdem
