// A moving wall in the projection (NUMERICS: moving solids): water and a body inside it, carried
// along together at one velocity without gravity, feel nothing. The fluid's predicted arrangement
// (eq. 8's n*) must hold the walls where their velocity carries them over the step too; a wall
// left where it was reads as a density error of |v| dt / l0 beside it and a pressure that drives
// the body (14 N/m on this block at 0.5 m/s before the fix, fluid_step.cpp).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "mpsdem/coupling/simulation.hpp"
#include "mpsdem/setup/read_case.hpp"
#include "support/case_text.hpp"

namespace mpsdem {
namespace {

// A square of water 0.4 m wide around a neutral square block 0.12 m wide (faces half a spacing
// from the lattice), all moving at `speed` along x; a tank far away closes the domain.
std::string carried_block(double speed) {
  return testing::case_head_2d(0.02, "", "[0.0, 0.0]") + fmt::format(R"(
[[walls]]
name = "far"
points = [[-1.0, 2.0], [-1.0, -1.0], [2.0, -1.0], [2.0, 2.0]]
[[fluid_regions]]
min = [0.0, 0.0]
max = [0.4, 0.4]
velocity = [{0:.3f}, 0.0]
[[bodies]]
name = "block"
polygon = [[0.14, 0.14], [0.26, 0.14], [0.26, 0.26], [0.14, 0.26]]
density = 1000.0
velocity = [{0:.3f}, 0.0]
)", speed);
}

struct Carried {
  double largest_load = 0.0;      // |pressure force| on the block [N/m]
  double largest_pressure = 0.0;  // on any particle [Pa]
  double speed_change = 0.0;      // of the block [m/s]
};

Carried carry(double speed) {
  Simulation<2> sim(build_scene(read_case<2>(toml::parse(carried_block(speed)))));
  Carried out;
  while (!sim.finished()) {
    sim.advance(sim.next_dt());
    sim.check_state();
    out.largest_load = std::max(out.largest_load, sim.body_loads()[0].pressure.force.norm());
    const auto& p = sim.particles().p;
    out.largest_pressure = std::max(out.largest_pressure, *std::max_element(p.begin(), p.end()));
  }
  out.speed_change = (sim.bodies()[0].state.velocity - Vec<2>(speed, 0.0)).norm();
  return out;
}

TEST(MovingWalls, CarriedWithTheWaterTheyFeelNothing) {
  const Carried still = carry(0.0), moving = carry(0.5);
  // At rest the lattice is at n0 everywhere inside: no pressure at all.
  EXPECT_LT(still.largest_pressure, 1e-6);
  // Carried at 0.5 m/s for 0.1 s (|v| dt = 0.025 l0 a step): the same to round-off. The scale of the error
  // this guards against: gamma rho |v| l0 / dt = 100 Pa, about 12 N/m on the block.
  EXPECT_LT(moving.largest_pressure, 1e-3);
  EXPECT_LT(moving.largest_load, 1e-4);
  EXPECT_LT(moving.speed_change, 1e-9);
}

}  // namespace
}  // namespace mpsdem
