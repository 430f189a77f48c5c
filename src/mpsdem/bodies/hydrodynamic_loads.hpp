#pragma once
// Loads of the fluid on the bodies: pressure (paper eq. 14-15, the integral of wall-particle
// pressure over panels that tile the body's outline, about l0^(d-1) each) and, reported apart, viscous shear (the reaction of the
// viscous term of eq. 2 that the body's particles exert on the fluid).
#include <vector>

#include "mpsdem/bodies/rigid_body.hpp"
#include "mpsdem/mps/parameters.hpp"
#include "mpsdem/neighbors/neighbor_list.hpp"

namespace mpsdem {

template <int D>
std::vector<Wrench<D>> pressure_loads(const ParticleSet<D>& ps, const std::vector<RigidBody<D>>& bodies);

// nbrs: pairs within re_laplacian.
template <int D>
std::vector<Wrench<D>> viscous_loads(const ParticleSet<D>& ps, const typename NeighborSearch<D>::Within& nbrs,
                                     const std::vector<RigidBody<D>>& bodies, const MpsParameters<D>& params);

}  // namespace mpsdem
