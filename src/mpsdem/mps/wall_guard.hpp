#pragma once
// No fluid particle through a wall. The pressure equation holds fluid off a wall only where there
// is pressure: a film one particle thick running down a dry slope (the wake of a slide) is free
// surface at p = 0 beside dry wall particles at p = 0, so nothing stops gravity pulling it into
// the wall (seen in the 3D flume: 1.22 l0 behind the slope). The guard puts a fluid particle whose
// centre has passed a solid's layer of wall particles back onto the solid's drawn surface (half a
// spacing in front of that layer) and removes the part of its velocity, relative to the wall,
// that goes into the wall (a perfectly inelastic wall contact).
#include <vector>

#include "mpsdem/neighbors/neighbor_list.hpp"
#include "mpsdem/particles/particle_set.hpp"

namespace mpsdem {

// For each fluid particle: the nearest solid particle within l0 (a dummy stands for the wall
// particle it mirrors) gives the surface, half a spacing out from the wall particle along its
// normal; a centre behind the wall particle, within its cell across the normal, is moved onto
// that surface. near: pairs within at least l0. Returns the number of particles moved; by_solid,
// when given, is set to those counts by the solid they were put back from: [0] the fixed walls,
// [1 + b] body b (sized to the largest body index among the solid particles). Each move also adds
// one to ps.put_back of the fluid particle and of the wall particle it came back from.
template <int D>
std::size_t keep_fluid_off_walls(ParticleSet<D>& ps, const NeighborList& near, double spacing,
                                 std::vector<std::size_t>* by_solid = nullptr);

}  // namespace mpsdem
