#include "mpsdem/probes/probes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

namespace mpsdem {

template <int D>
double probe_pressure(const ParticleSet<D>& ps, const Vec<D>& point, double radius) {
  const Kernel w{radius};
  double sw = 0.0, swp = 0.0;
  const std::size_t n = ps.size();
#pragma omp parallel for reduction(+ : sw, swp) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (ps.kind[i] == Kind::Dummy) continue;
    const double wi = w((ps.x[i] - point).norm());
    sw += wi;
    swp += wi * ps.p[i];
  }
  return sw > 0.0 ? swp / sw : 0.0;
}

template <int D>
double probe_elevation(const ParticleSet<D>& ps, const Vec<D>& point, double half_width) {
  double top = -std::numeric_limits<double>::infinity();
  const std::size_t n = ps.size();
#pragma omp parallel for reduction(max : top) schedule(static)
  for (std::size_t i = ps.fluid_begin; i < n; ++i) {
    double h2 = 0.0;
    for (int d = 0; d < D - 1; ++d) h2 += (ps.x[i][d] - point[d]) * (ps.x[i][d] - point[d]);
    if (h2 < half_width * half_width) top = std::max(top, ps.x[i][D - 1]);
  }
  return std::isfinite(top) ? top : std::numeric_limits<double>::quiet_NaN();
}

template <int D>
double probe_surface_by_density(const ParticleSet<D>& ps, const Vec<D>& point, double radius, double threshold) {
  const Kernel w{radius};
  std::vector<Vec<D>> near;  // the fluid within `radius` of the line
  double top = -std::numeric_limits<double>::infinity(), bottom = -top;
  for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
    double h2 = 0.0;
    for (int d = 0; d < D - 1; ++d) h2 += (ps.x[i][d] - point[d]) * (ps.x[i][d] - point[d]);
    if (h2 >= radius * radius) continue;
    near.push_back(ps.x[i]);
    top = std::max(top, ps.x[i][D - 1]);
    bottom = std::min(bottom, ps.x[i][D - 1]);
  }
  const auto field = [&](double height) {
    Vec<D> r = point;
    r[D - 1] = height;
    double f = 0.0;
    for (const Vec<D>& x : near) f += w((x - r).norm());
    return f;
  };
  // Down from where the field is 0 in steps of radius / 32, then bisection between the last two.
  const double step = radius / 32.0;
  double above = top + radius;
  const int steps = near.empty() ? 0 : static_cast<int>((top + radius - bottom) / step) + 1;
  for (int k = 1; k <= steps; ++k) {
    double below = top + radius - k * step;
    if (field(below) < threshold) {
      above = below;
      continue;
    }
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (above + below);
      (field(mid) < threshold ? above : below) = mid;
    }
    return 0.5 * (above + below);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

template <int D>
double probe_front(const ParticleSet<D>& ps, const Vec<D>& direction) {
  double front = -std::numeric_limits<double>::infinity();
  const std::size_t n = ps.size();
#pragma omp parallel for reduction(max : front) schedule(static)
  for (std::size_t i = ps.fluid_begin; i < n; ++i) front = std::max(front, ps.x[i].dot(direction));
  return std::isfinite(front) ? front : std::numeric_limits<double>::quiet_NaN();
}

template <int D>
Vec<D> probe_velocity(const ParticleSet<D>& ps, const Vec<D>& point, double radius) {
  const Kernel w{radius};
  double sw = 0.0;
  Vec<D> swu = Vec<D>::Zero();
  for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
    const double wi = w((ps.x[i] - point).norm());
    if (wi == 0.0) continue;
    sw += wi;
    swu += wi * ps.v[i];
  }
  return sw > 0.0 ? Vec<D>(swu / sw) : Vec<D>::Constant(std::numeric_limits<double>::quiet_NaN());
}

template <int D>
std::pair<Vec<D>, Vec<D>> bounding_box(const ParticleSet<D>& ps, const std::vector<std::uint32_t>& ids, double margin) {
  Vec<D> lo = Vec<D>::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::uint32_t j : ids) {
    lo = lo.cwiseMin(ps.x[j]);
    hi = hi.cwiseMax(ps.x[j]);
  }
  return {lo - Vec<D>::Constant(margin), hi + Vec<D>::Constant(margin)};
}

template <int D>
Vec<D> probe_wall_force(const ParticleSet<D>& ps, const PointGrid<D>& grid, const std::pair<Vec<D>, Vec<D>>& reach,
                        const Kernel& w, double n0, double volume, bool dummy_pressure) {
  Vec<D> f = Vec<D>::Zero();
  const double c = volume * D / n0;
  for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
    if (!in_box(ps.x[i], reach.first, reach.second)) continue;
    grid.for_each_within(ps.x[i], w.re, [&](std::size_t j, double r) {
      const double wij = w(r);
      if (wij == 0.0) return;
      const double pj = ps.kind[j] == Kind::Wall || dummy_pressure ? ps.p[j] : 0.0;
      f += (c * (ps.p[i] + pj) * wij / (r * r)) * (ps.x[j] - ps.x[i]);
    });
  }
  return f;
}

// The fixed wall's particles (those inside the box, if given), in particle order.
template <int D>
std::vector<std::uint32_t> wall_particles(const Scene<D>& scene, int wall, const std::pair<Vec<D>, Vec<D>>* box) {
  std::vector<std::uint32_t> out;
  for (std::size_t j = 0; j < scene.fixed_wall_of.size(); ++j) {
    if (scene.fixed_wall_of[j] != wall) continue;
    const Vec<D>& x = scene.particles.x[j];
    if (box && !in_box(x, box->first, box->second)) continue;
    out.push_back(static_cast<std::uint32_t>(j));
  }
  return out;
}

template <int D>
RunUpProbe<D>::RunUpProbe(const Scene<D>& scene, int wall, const std::pair<Vec<D>, Vec<D>>* box, double reach)
    : grid_(reach), reach_(reach), offset_(0.5 * scene.spec.mps.spacing) {
  const auto ids = wall_particles(scene, wall, box);
  for (std::uint32_t j : ids) grid_.insert(scene.particles.x[j], j);
  std::tie(lo_, hi_) = bounding_box(scene.particles, ids, reach);
}

template <int D>
double RunUpProbe<D>::elevation(const ParticleSet<D>& ps) const {
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
    const Vec<D>& x = ps.x[i];
    if (x[D - 1] <= top || !in_box(x, lo_, hi_)) continue;
    if (grid_.any_within(x, reach_)) top = x[D - 1];
  }
  return std::isfinite(top) ? top + offset_ : std::numeric_limits<double>::quiet_NaN();
}

template <int D>
WallForceProbe<D>::WallForceProbe(const Scene<D>& scene, int wall, const std::pair<Vec<D>, Vec<D>>* box)
    : grid_(scene.spec.mps.w_density.re),
      w_(scene.spec.mps.w_density),
      n0_(scene.spec.mps.n0()),
      volume_(scene.spec.mps.particle_volume()),
      dummy_pressure_(scene.spec.mps.pressure_operator == PressureOperator::Laplacian) {
  const auto ids = wall_particles(scene, wall, box);
  particles_ = ids.size();
  for (std::uint32_t j : ids) grid_.insert(scene.particles.x[j], j);
  reach_ = bounding_box(scene.particles, ids, w_.re);
}

template <int D>
Vec<D> WallForceProbe<D>::force(const ParticleSet<D>& ps) const {
  return probe_wall_force(ps, grid_, reach_, w_, n0_, volume_, dummy_pressure_);
}

namespace {

std::vector<std::string> axis_columns(int d, const std::string& prefix, const std::string& unit) {
  std::vector<std::string> out;
  for (int k = 0; k < d; ++k) out.push_back(fmt::format("{}{}_{}", prefix, "xyz"[k], unit));
  return out;
}

}  // namespace

template <int D>
std::string describe_probe(const Scene<D>& scene, const ProbeSpec<D>& s) {
  using T = typename ProbeSpec<D>::Type;
  const std::pair<Vec<D>, Vec<D>> box{s.box_min, s.box_max};
  const std::string in_box =
      s.in_box ? fmt::format(" inside [({}), ({})]", fmt::join(s.box_min, ", "), fmt::join(s.box_max, ", ")) : "";
  switch (s.type) {
    case T::Pressure:
      return fmt::format("pressure probe '{}' at ({}), kernel-weighted mean over fluid and wall particles within {:g} m",
                         s.name, fmt::join(s.position, ", "), s.radius);
    case T::WaveGauge:
      if (s.surface_density > 0.0)
        return fmt::format("wave gauge '{}' at horizontal ({}): the highest height where the fluid's number density "
                           "(eq. 3's weight within {:g} m) is half its bulk mean ({:.4g})",
                           s.name, fmt::join(s.position.head(D - 1), ", "), s.radius, s.surface_density);
      return fmt::format("wave gauge '{}' at horizontal ({}): top of the highest fluid particle (centre + {:g} m) "
                         "within {:g} m", s.name, fmt::join(s.position.head(D - 1), ", "), s.surface_offset, s.radius);
    case T::SurgeFront:
      return fmt::format("surge front '{}': largest fluid position along ({}), plus half a spacing (the particle's "
                         "cell)", s.name, fmt::join(s.direction, ", "));
    case T::Velocity:
      return fmt::format("velocity probe '{}' at ({}), kernel-weighted mean over fluid particles within {:g} m (nan "
                         "when dry)", s.name, fmt::join(s.position, ", "), s.radius);
    case T::WallForce:
      return fmt::format("wall force '{}': the fluid's pressure force on {} particles (wall and dummy) of wall '{}'{}: "
                         "the reaction to their pairs' share of each fluid particle's pressure force (eq. 4 as "
                         "-D^T p, V = l0^d)",
                         s.name, wall_particles(scene, s.wall, s.in_box ? &box : nullptr).size(),
                         scene.spec.walls[s.wall].name, in_box);
    case T::RunUp:
      return fmt::format("run-up '{}' on {} particles of wall '{}'{}: top of the highest fluid particle (centre + {:g} "
                         "m) within {:g} m of them (nan when none)",
                         s.name, wall_particles(scene, s.wall, s.in_box ? &box : nullptr).size(),
                         scene.spec.walls[s.wall].name, in_box, s.surface_offset, s.radius);
  }
  return s.name;
}

template <int D>
ProbeSet<D>::ProbeSet(const Scene<D>& scene, const std::filesystem::path& dir)
    : specs_(scene.spec.probes), walls_(specs_.size()), run_ups_(specs_.size()) {
  using T = typename ProbeSpec<D>::Type;
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    const auto& s = specs_[k];
    const std::pair<Vec<D>, Vec<D>> box{s.box_min, s.box_max};
    std::vector<std::string> columns;
    switch (s.type) {
      case T::Pressure: columns = {"pressure_Pa"}; break;
      case T::WaveGauge: columns = {"elevation_m"}; break;
      case T::SurgeFront: columns = {"front_m"}; break;
      case T::Velocity: columns = axis_columns(D, "v", "m_s"); break;
      case T::WallForce:
        walls_[k] = WallForceProbe<D>(scene, s.wall, s.in_box ? &box : nullptr);
        columns = axis_columns(D, "f", D == 2 ? "N_per_m" : "N");
        break;
      case T::RunUp:
        run_ups_[k] = RunUpProbe<D>(scene, s.wall, s.in_box ? &box : nullptr, s.radius);
        columns = {"elevation_m"};
        break;
    }
    const std::vector<std::string> comment{
        describe_probe(scene, s),
        D == 2 && s.type == T::WallForce ? "time in s; force per metre of width" : "time in s"};
    series_.emplace_back(dir / (s.name + ".csv"), comment, columns);
  }
}

template <int D>
void ProbeSet<D>::sample(double time, const ParticleSet<D>& ps) {
  using T = typename ProbeSpec<D>::Type;
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    const auto& s = specs_[k];
    std::vector<double> row;
    auto add_vec = [&](const Vec<D>& v) { row.assign(v.data(), v.data() + D); };
    switch (s.type) {
      case T::Pressure: row = {probe_pressure(ps, s.position, s.radius)}; break;
      case T::WaveGauge:
        row = {s.surface_density > 0.0 ? probe_surface_by_density(ps, s.position, s.radius, s.surface_density)
                                       : probe_elevation(ps, s.position, s.radius) + s.surface_offset};
        break;
      case T::SurgeFront: row = {probe_front(ps, s.direction) + s.surface_offset}; break;
      case T::Velocity: add_vec(probe_velocity(ps, s.position, s.radius)); break;
      case T::WallForce: add_vec(walls_[k].force(ps)); break;
      case T::RunUp: row = {run_ups_[k].elevation(ps)}; break;
    }
    series_[k].add(time, row);
  }
}

template <int D>
void ProbeSet<D>::flush() const {
  for (const auto& s : series_) s.flush();
}

template <int D>
void ProbeSet<D>::load_existing(double t_max) {
  for (auto& s : series_) s.load_existing(t_max);
}

template std::pair<Vec<2>, Vec<2>> bounding_box<2>(const ParticleSet<2>&, const std::vector<std::uint32_t>&, double);
template std::pair<Vec<3>, Vec<3>> bounding_box<3>(const ParticleSet<3>&, const std::vector<std::uint32_t>&, double);
template std::string describe_probe<2>(const Scene<2>&, const ProbeSpec<2>&);
template std::string describe_probe<3>(const Scene<3>&, const ProbeSpec<3>&);
template class RunUpProbe<2>;
template class RunUpProbe<3>;
template class WallForceProbe<2>;
template class WallForceProbe<3>;
template class ProbeSet<2>;
template class ProbeSet<3>;
template double probe_pressure<2>(const ParticleSet<2>&, const Vec<2>&, double);
template double probe_pressure<3>(const ParticleSet<3>&, const Vec<3>&, double);
template double probe_elevation<2>(const ParticleSet<2>&, const Vec<2>&, double);
template double probe_elevation<3>(const ParticleSet<3>&, const Vec<3>&, double);
template double probe_surface_by_density<2>(const ParticleSet<2>&, const Vec<2>&, double, double);
template double probe_surface_by_density<3>(const ParticleSet<3>&, const Vec<3>&, double, double);
template double probe_front<2>(const ParticleSet<2>&, const Vec<2>&);
template double probe_front<3>(const ParticleSet<3>&, const Vec<3>&);
template Vec<2> probe_velocity<2>(const ParticleSet<2>&, const Vec<2>&, double);
template Vec<3> probe_velocity<3>(const ParticleSet<3>&, const Vec<3>&, double);
template Vec<2> probe_wall_force<2>(const ParticleSet<2>&, const PointGrid<2>&, const std::pair<Vec<2>, Vec<2>>&,
                                    const Kernel&, double, double, bool);
template Vec<3> probe_wall_force<3>(const ParticleSet<3>&, const PointGrid<3>&, const std::pair<Vec<3>, Vec<3>>&,
                                    const Kernel&, double, double, bool);

}  // namespace mpsdem
