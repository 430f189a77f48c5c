// Bodies in water: flotation, the Qiu et al. (2017) rising block, a block resting on the floor
// under water (NUMERICS trap 1) and a neutrally buoyant block slowing down (trap 4).
#include <gtest/gtest.h>

#include <cmath>

#include "support/reference.hpp"
#include "support/block_on_floor.hpp"
#include "support/run_case.hpp"

namespace mpsdem {
namespace {

// Top of the water (highest fluid particle + l0/2) among the fluid particles at positions `near`
// accepts.
template <int D, class Near>
double water_level(const ParticleSet<D>& ps, Near near, double l0) {
  double top = -1e9;
  for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
    if (near(ps.x[i])) top = std::max(top, ps.x[i][D - 1]);
  }
  return top + 0.5 * l0;
}

// In a strip |x - x0| < half (2D).
double water_level(const ParticleSet<2>& ps, double x0, double half, double l0) {
  return water_level<2>(ps, [&](const Vec<2>& x) { return std::abs(x.x() - x0) < half; }, l0);
}

TEST(Flotation, HalfSubmergedAtDensity500) {
  auto sim = testing::load_simulation<2>("floating_block", {"numerics.spacing=0.01", "time.end=1.5"});
  const double l0 = 0.01, h = 0.1;
  double draft = 0.0;
  int samples = 0;
  testing::run_until(sim, 1.5, [&](const Simulation<2>& s) {
    if (s.time() < 1.0) return;
    const double level = 0.5 * (water_level(s.particles(), 0.12, 0.05, l0) + water_level(s.particles(), 0.48, 0.05, l0));
    draft += level - (s.bodies()[0].state.position.y() - 0.5 * h);
    ++samples;
  });
  draft /= samples;
  std::printf("density 500: submerged depth %.4f m of %.4f m (%+.2f l0 from half)\n", draft, h, (draft - 0.5 * h) / l0);
  EXPECT_NEAR(draft, 0.5 * h, testing::tolerance("floating_block", "draft") * l0);
}

// The same in 3D: a cube of density 500, heave only, in a square tank; the level is read in the
// tank's four corner columns, away from the cube.
TEST(Flotation, HalfSubmergedAtDensity500In3D) {
  auto sim = testing::load_simulation<3>("floating_block", {}, "box_3d.toml");
  const double l0 = sim.spec().mps.spacing, h = 0.1, end = sim.spec().time.end;
  const Vec<3> lo = sim.spec().walls[0].min, hi = sim.spec().walls[0].max;
  const auto corner = [&](const Vec<3>& x) {
    return (x.x() < lo.x() + 5 * l0 || x.x() > hi.x() - 5 * l0) && (x.y() < lo.y() + 5 * l0 || x.y() > hi.y() - 5 * l0);
  };
  double draft = 0.0;
  int samples = 0;
  testing::run_until(sim, end, [&](const Simulation<3>& s) {
    if (s.time() < end - 0.4) return;
    draft += water_level<3>(s.particles(), corner, l0) - (s.bodies()[0].state.position.z() - 0.5 * h);
    ++samples;
  });
  draft /= samples;
  std::printf("3D, density 500: submerged depth %.4f m of %.4f m (%+.2f l0 from half)\n", draft, h, (draft - 0.5 * h) / l0);
  EXPECT_NEAR(draft, 0.5 * h, testing::tolerance("floating_block", "draft") * l0);
}

// Guard of NUMERICS trap 1: without the contact film the block would press with its full weight
// (98 N/m) or float free (0). The 2 % target is in tests/validation (measured -5 % today).
TEST(BlockOnFloor, PressesWithItsSubmergedWeight) {
  const double force = testing::block_on_floor_contact_force();
  const double expected = testing::kBlockOnFloorSubmergedWeight;
  EXPECT_NEAR(force, expected, testing::tolerance("block_on_floor", "contact_force", "guard") * expected);
}

TEST(BlockOnFloor, LighterThanWaterRises) {
  auto sim = testing::load_simulation<2>("block_on_floor", {"bodies[0].density=900"});
  const double y0 = sim.bodies()[0].state.position.y();
  testing::run_until(sim, 0.4, [](const Simulation<2>&) {});
  const double rise = sim.bodies()[0].state.position.y() - y0;
  std::printf("block of density 900 on the floor: rose %.4f m in 0.4 s\n", rise);
  EXPECT_GT(rise, sim.spec().mps.spacing);
}

}  // namespace
}  // namespace mpsdem
