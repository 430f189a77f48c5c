#pragma once
// Does the fluid lattice fit the tank? The lattice (numerics.lattice_origin + l0 k) puts a fluid
// particle's cell face on a wall only where the wall lies half a spacing from a lattice node; a
// tank whose walls are not a whole number of spacings apart leaves a gap at the far wall (or packs
// the fluid against it), and the water slumps into the gap when the run starts. Checked on the
// walls' and the bodies' axis-aligned faces that touch fluid; reported as warnings (the case may mean
// it). numerics.lattice_anchor puts the cells' faces through a chosen point at any spacing.
#include <string>
#include <vector>

#include "mpsdem/setup/scene.hpp"

namespace mpsdem {

template <int D>
std::vector<std::string> lattice_fit_warnings(const Scene<D>& scene);

}  // namespace mpsdem
