// Checkpoint state of a Simulation (see simulation.hpp, write_state / read_state).
#include <fmt/format.h>

#include <algorithm>

#include "mpsdem/coupling/simulation.hpp"
#include "mpsdem/io/binary_stream.hpp"

namespace mpsdem {

namespace {

template <int D>
void put_wrench(BinaryWriter& w, const Wrench<D>& x) {
  w.put(x.force);
  w.put(x.moment);
}

template <int D>
Wrench<D> get_wrench(BinaryReader& r) {
  Wrench<D> x;
  x.force = r.get<Vec<D>>();
  x.moment = r.get<Angular<D>>();
  return x;
}

template <int D>
void put_orientation(BinaryWriter& w, const Orientation<D>& q) {
  if constexpr (D == 2) {
    w.put(q);
  } else {
    w.put(q.coeffs().eval());
  }
}

template <int D>
Orientation<D> get_orientation(BinaryReader& r) {
  if constexpr (D == 2) {
    return r.get<double>();
  } else {
    Orientation<D> q;
    q.coeffs() = r.get<Eigen::Vector4d>();
    return q;
  }
}

template <class T>
void read_same_size(BinaryReader& r, std::vector<T>& v, const char* what) {
  const std::size_t expected = v.size();
  r.get_vector(v);
  if (v.size() != expected) r.fail(fmt::format("{} has {} entries, the case {}", what, v.size(), expected));
}

}  // namespace

template <int D>
void Simulation<D>::write_state(BinaryWriter& w) const {
  w.put(time_);
  w.put<std::uint64_t>(step_);
  const auto& ps = scene_.particles;
  w.put<std::uint64_t>(ps.fluid_begin);
  w.put_vector(ps.x);
  w.put_vector(ps.v);
  w.put_vector(ps.p);
  w.put_vector(ps.p_solved);
  w.put_vector(ps.n);
  w.put_vector(ps.kind);
  w.put_vector(ps.body);
  w.put_vector(ps.normal);
  w.put_vector(ps.mirror);
  w.put_vector(ps.surface);
  w.put_vector(ps.dem);
  w.put_vector(ps.film);
  w.put_vector(ps.id);
  w.put_vector(ps.put_back);
  w.put<std::uint64_t>(scene_.bodies.size());
  for (std::size_t b = 0; b < scene_.bodies.size(); ++b) {
    const auto& s = scene_.bodies[b].state;
    w.put(s.position);
    put_orientation<D>(w, s.orientation);
    w.put(s.velocity);
    w.put(s.omega);
    const auto& l = loads_[b];
    for (const auto* x : {&l.pressure, &l.viscous, &l.contact_normal, &l.contact_tangential, &l.gravity}) {
      put_wrench(w, *x);
    }
    w.put<std::uint64_t>(dem_stats_[b].contacts);
    w.put(dem_stats_[b].max_overlap);
  }
  w.put<std::uint64_t>(relaxed_fluid_.size());
  for (const auto& x : relaxed_fluid_) put_wrench(w, x);
  w.put<std::uint8_t>(first_body_step_ ? 1 : 0);
  w.put<std::uint64_t>(removed_fluid_);
  w.put<std::uint64_t>(wall_corrections_);
  w.put_vector(wall_corrections_by_solid_);
  // DEM histories, in key order (the map's own order is not reproducible).
  std::vector<std::uint64_t> keys;
  for (const auto& kv : scene_.dem.history()) keys.push_back(kv.first);
  std::sort(keys.begin(), keys.end());
  std::vector<Vec<D>> springs;
  for (auto k : keys) springs.push_back(scene_.dem.history().at(k));
  w.put_vector(keys);
  w.put_vector(springs);
  w.put_vector(search_.positions_at_build());
  w.put<std::uint64_t>(search_.builds());
}

template <int D>
void Simulation<D>::read_state(BinaryReader& r) {
  time_ = r.get<double>();
  step_ = r.get<std::uint64_t>();
  auto& ps = scene_.particles;
  if (r.get<std::uint64_t>() != ps.fluid_begin) r.fail("its solid particles differ from the case's");
  // Fluid particles may have been removed (numerics.remove_escaped_fluid): the saved count rules.
  const std::size_t case_size = ps.size();
  r.get_vector(ps.x);
  if (ps.x.size() > case_size || ps.x.size() < ps.fluid_begin) r.fail("a particle count the case cannot have");
  for (auto* v : {&ps.v, &ps.normal}) v->resize(ps.x.size());
  ps.p.resize(ps.x.size());
  ps.p_solved.resize(ps.x.size());
  ps.n.resize(ps.x.size());
  ps.kind.resize(ps.x.size());
  ps.body.resize(ps.x.size());
  ps.mirror.resize(ps.x.size());
  ps.surface.resize(ps.x.size());
  ps.dem.resize(ps.x.size());
  ps.film.resize(ps.x.size());
  ps.id.resize(ps.x.size());
  ps.put_back.resize(ps.x.size());
  read_same_size(r, ps.v, "velocity");
  read_same_size(r, ps.p, "pressure");
  read_same_size(r, ps.p_solved, "solved pressure");
  read_same_size(r, ps.n, "number density");
  read_same_size(r, ps.kind, "kind");
  read_same_size(r, ps.body, "body");
  read_same_size(r, ps.normal, "normal");
  read_same_size(r, ps.mirror, "mirror");
  read_same_size(r, ps.surface, "surface");
  read_same_size(r, ps.dem, "dem");
  read_same_size(r, ps.film, "film");
  read_same_size(r, ps.id, "particle id");
  read_same_size(r, ps.put_back, "wall guard counts");
  const auto nb = r.get<std::uint64_t>();
  if (nb != scene_.bodies.size()) r.fail(fmt::format("it has {} bodies, the case {}", nb, scene_.bodies.size()));
  for (std::size_t b = 0; b < nb; ++b) {
    auto& s = scene_.bodies[b].state;
    s.position = r.get<Vec<D>>();
    s.orientation = get_orientation<D>(r);
    s.velocity = r.get<Vec<D>>();
    s.omega = r.get<Angular<D>>();
    auto& l = loads_[b];
    for (auto* x : {&l.pressure, &l.viscous, &l.contact_normal, &l.contact_tangential, &l.gravity}) {
      *x = get_wrench<D>(r);
    }
    dem_stats_[b].contacts = r.get<std::uint64_t>();
    dem_stats_[b].max_overlap = r.get<double>();
  }
  const auto nr = r.get<std::uint64_t>();
  if (nr != 0 && nr != nb) r.fail("relaxed loads for another number of bodies");
  relaxed_fluid_.resize(nr);
  for (auto& x : relaxed_fluid_) x = get_wrench<D>(r);
  first_body_step_ = r.get<std::uint8_t>() != 0;
  removed_fluid_ = r.get<std::uint64_t>();
  wall_corrections_ = r.get<std::uint64_t>();
  r.get_vector(wall_corrections_by_solid_);
  if (wall_corrections_by_solid_.size() != 1 + nb) r.fail("wall-guard counts for another number of bodies");
  std::vector<std::uint64_t> keys;
  std::vector<Vec<D>> springs;
  r.get_vector(keys);
  r.get_vector(springs);
  if (keys.size() != springs.size()) r.fail("damaged DEM contact histories");
  auto& h = scene_.dem.history();
  h.clear();
  for (std::size_t k = 0; k < keys.size(); ++k) h.emplace(keys[k], springs[k]);
  std::vector<Vec<D>> x_at_build;
  r.get_vector(x_at_build);
  if (x_at_build.size() != ps.size()) r.fail("neighbour-list positions for another particle count");
  search_.rebuild_at(x_at_build, r.get<std::uint64_t>());
}

template void Simulation<2>::write_state(BinaryWriter&) const;
template void Simulation<3>::write_state(BinaryWriter&) const;
template void Simulation<2>::read_state(BinaryReader&);
template void Simulation<3>::read_state(BinaryReader&);

}  // namespace mpsdem
