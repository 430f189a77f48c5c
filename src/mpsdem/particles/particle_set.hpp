#pragma once
// Particle state as a structure of arrays. Layout contract: fixed-wall particles first, then each
// body's particles as one contiguous range, then fluid particles from `fluid_begin` to the end, so
// fluid can be reordered or removed without touching the solids.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mpsdem/core/vec.hpp"

namespace mpsdem {

enum class Kind : std::uint8_t {
  Fluid = 0,
  Wall = 1,   // solid boundary layer: pressure solved on it (eq. 8), pressure integrated on bodies
  Dummy = 2,  // solid filler behind the wall layer: number density only, pressure copied from a wall
};

inline constexpr std::int32_t kNoBody = -1;

template <int D>
struct ParticleSet {
  std::vector<Vec<D>> x;               // position [m]
  std::vector<Vec<D>> v;               // velocity [m/s] (solids: the rigid velocity at the particle)
  std::vector<double> p;               // pressure [Pa]
  std::vector<double> p_solved;        // the last PPE solution before negative pressures were
                                       // clamped [Pa]: the next solve's initial guess
  std::vector<double> n;               // number density (eq. 3 summed), dimensionless
  std::vector<Kind> kind;
  std::vector<std::int32_t> body;      // owning body index, kNoBody for fixed walls and fluid
  std::vector<Vec<D>> normal;          // solids: unit normal pointing into the fluid; fluid: zero
  std::vector<std::int32_t> mirror;    // dummy: the wall particle whose pressure it carries; else -1
  std::vector<std::uint8_t> surface;   // 1 where the particle is on the free surface (p = 0)
  std::vector<std::uint8_t> dem;       // 1 where the particle also takes part in DEM contact
  std::vector<std::uint8_t> film;      // 1 on solid particles in contact with another solid: their
                                       // pressure is prescribed (the wet contact film), not solved
  std::vector<std::uint32_t> id;       // the particle's index when the case was set up: it follows
                                       // the particle through reordering and removals (output)
  std::vector<std::uint32_t> put_back; // the wall guard's corrections so far (output): on a fluid
                                       // particle, the times it was put back out of a wall; on a
                                       // wall particle, the fluid particles put back from it
  std::size_t fluid_begin = 0;         // first fluid index (see layout contract above)

  std::size_t size() const { return x.size(); }
  std::size_t fluid_count() const { return x.size() - fluid_begin; }
  bool is_fluid(std::size_t i) const { return kind[i] == Kind::Fluid; }

  void add(const Vec<D>& pos, Kind k, std::int32_t body_id = kNoBody,
           const Vec<D>& nrm = Vec<D>::Zero(), std::int32_t mirror_id = -1) {
    x.push_back(pos);
    v.push_back(Vec<D>::Zero());
    p.push_back(0.0);
    p_solved.push_back(0.0);
    n.push_back(0.0);
    kind.push_back(k);
    body.push_back(body_id);
    normal.push_back(nrm);
    mirror.push_back(mirror_id);
    surface.push_back(0);
    dem.push_back(0);
    film.push_back(0);
    id.push_back(static_cast<std::uint32_t>(id.size()));
    put_back.push_back(0);
  }

  // Keeps the particles for which keep[i] is true, in order; returns the old index of each kept one.
  std::vector<std::size_t> compact(const std::vector<std::uint8_t>& keep);

  // Reorders the particles: new particle k is old particle order[k]. Indices stored in `mirror`
  // are remapped. Used to sort the fluid range for memory locality and to remove particles.
  void permute(const std::vector<std::size_t>& order);
};

}  // namespace mpsdem
