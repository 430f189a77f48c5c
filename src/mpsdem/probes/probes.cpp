#include "mpsdem/probes/probes.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "mpsdem/mps/kernel.hpp"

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
double probe_front(const ParticleSet<D>& ps, const Vec<D>& direction) {
  double front = -std::numeric_limits<double>::infinity();
  const std::size_t n = ps.size();
#pragma omp parallel for reduction(max : front) schedule(static)
  for (std::size_t i = ps.fluid_begin; i < n; ++i) front = std::max(front, ps.x[i].dot(direction));
  return std::isfinite(front) ? front : std::numeric_limits<double>::quiet_NaN();
}

template <int D>
ProbeSet<D>::ProbeSet(const std::vector<ProbeSpec<D>>& specs, const std::filesystem::path& dir)
    : specs_(specs) {
  using T = typename ProbeSpec<D>::Type;
  for (const auto& s : specs_) {
    std::vector<std::string> comment;
    std::string column;
    switch (s.type) {
      case T::Pressure:
        comment.push_back(fmt::format("pressure probe '{}' at ({}), kernel-weighted mean over fluid and wall "
                                      "particles within {} m", s.name, fmt::join(s.position, ", "), s.radius));
        column = "pressure_Pa";
        break;
      case T::WaveGauge:
        comment.push_back(fmt::format("wave gauge '{}' at horizontal ({}): top of the highest fluid particle "
                                      "(centre + {} m) within {} m",
                                      s.name, fmt::join(s.position.head(D - 1), ", "), s.surface_offset, s.radius));
        column = "elevation_m";
        break;
      case T::SurgeFront:
        comment.push_back(fmt::format("surge front '{}': largest fluid position along ({}), plus half a "
                                      "spacing (the particle's cell)", s.name, fmt::join(s.direction, ", ")));
        column = "front_m";
        break;
    }
    comment.push_back("time in s");
    series_.emplace_back(dir / (s.name + ".csv"), comment, std::vector<std::string>{column});
  }
}

template <int D>
void ProbeSet<D>::sample(double time, const ParticleSet<D>& ps) {
  using T = typename ProbeSpec<D>::Type;
  for (std::size_t k = 0; k < specs_.size(); ++k) {
    const auto& s = specs_[k];
    double v = 0.0;
    switch (s.type) {
      case T::Pressure: v = probe_pressure(ps, s.position, s.radius); break;
      case T::WaveGauge: v = probe_elevation(ps, s.position, s.radius) + s.surface_offset; break;
      case T::SurgeFront: v = probe_front(ps, s.direction) + s.surface_offset; break;
    }
    series_[k].add(time, {v});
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

template class ProbeSet<2>;
template class ProbeSet<3>;
template double probe_pressure<2>(const ParticleSet<2>&, const Vec<2>&, double);
template double probe_pressure<3>(const ParticleSet<3>&, const Vec<3>&, double);
template double probe_elevation<2>(const ParticleSet<2>&, const Vec<2>&, double);
template double probe_elevation<3>(const ParticleSet<3>&, const Vec<3>&, double);
template double probe_front<2>(const ParticleSet<2>&, const Vec<2>&);
template double probe_front<3>(const ParticleSet<3>&, const Vec<3>&);

}  // namespace mpsdem
