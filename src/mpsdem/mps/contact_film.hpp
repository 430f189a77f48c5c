#pragma once
// Where two solids touch (a slide resting on the ramp), their wall and dummy particles lie within
// each other's kernel support with no fluid between them: solved as usual, their number density
// exceeds n0 and a spurious pressure lifts the slide; dropped, no pressure acts under the slide and
// its buoyancy is lost (NUMERICS trap 1). In the experiments the surfaces are wet and the water
// pressure reaches under the block. So the wall particles of a solid that touch another solid are
// taken out of the pressure equation and given the pressure of the wet film between them: the
// hydrostatic extrapolation p_k + rho g.(s_i - s_k) from the nearest wet wall particles k of the same
// solid, using their last solved pressure (s: the surface point half a spacing out along the
// particle's normal, where a wall particle's pressure acts). The value enters the PPE as a Dirichlet condition.
#include "mpsdem/neighbors/neighbor_list.hpp"
#include "mpsdem/particles/particle_set.hpp"

namespace mpsdem {

struct ContactFilmStats {
  std::size_t film = 0;  // wall particles with a prescribed film pressure
};

// contact_radius: a wall particle with a particle of another solid closer than this is in
// contact. Sets ps.film, ps.surface and ps.p of those particles.
template <int D>
ContactFilmStats apply_contact_film(ParticleSet<D>& ps, const typename NeighborSearch<D>::Within& nbrs,
                                    double contact_radius, double density, const Vec<D>& gravity,
                                    double half_spacing);

}  // namespace mpsdem
