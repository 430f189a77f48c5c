#pragma once
// The block_on_floor case (NUMERICS trap 1): mean contact force of a density-2000 block resting
// on the floor under still water, averaged over 0.3 s <= t <= 0.4 s [N per metre of width].
#include <cstdio>

#include "support/run_case.hpp"

namespace mpsdem::testing {

// (rho_s - rho_w) g V for the 0.1 m x 0.05 m block [N/m].
constexpr double kBlockOnFloorSubmergedWeight = (2000.0 - 1000.0) * 9.81 * 0.1 * 0.05;

inline double block_on_floor_contact_force() {
  auto sim = load_simulation<2>("block_on_floor");
  double force = 0.0;
  int n = 0;
  run_until(sim, 0.4, [&](const Simulation<2>& s) {
    if (s.time() < 0.3) return;
    force += s.body_loads()[0].contact_normal.force.y();
    ++n;
  });
  force /= n;
  std::printf("block of density 2000 on the floor: contact force %.3f N/m, (rho_s - rho_w) g V = %.3f N/m (%+.2f %%)\n",
              force, kBlockOnFloorSubmergedWeight,
              100 * (force - kBlockOnFloorSubmergedWeight) / kBlockOnFloorSubmergedWeight);
  return force;
}

}  // namespace mpsdem::testing
