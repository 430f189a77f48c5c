// The coarse Heinrich submarine slide does not depend on the fluid time step: the CFL step of the
// default suite against a fixed step five times smaller (docs/validation.md, "time step"). About
// 15 minutes on one core, so behind the "heavy" label.
#include <gtest/gtest.h>

#include <cmath>

#include "support/reference.hpp"
#include "support/run_case.hpp"

namespace mpsdem {
namespace {

// Drop of the wedge's centre of mass 0.8 s after its release [m].
double drop_after_release(const std::vector<std::string>& step) {
  std::vector<std::string> sets = {"numerics.spacing=0.02", "output.interval=1.0"};
  sets.insert(sets.end(), step.begin(), step.end());
  auto sim = testing::load_simulation<2>("heinrich_submarine", sets);
  const double t_end = sim.spec().bodies[0].release_time + 0.8;
  const double y0 = sim.bodies()[0].state.position.y();
  testing::run_until(sim, t_end, [](const Simulation<2>&) {});
  return y0 - sim.bodies()[0].state.position.y();
}

TEST(Heinrich, SlideIndependentOfTheFluidStep) {
  const double cfl = drop_after_release({"time.dt=", "time.cfl=0.2", "time.dt_max=5e-4", "time.end=1.0"});
  const double fine = drop_after_release({"time.dt=1e-4", "time.end=1.0"});
  std::printf("drop 0.8 s after the release: CFL 0.2 (dt <= 5e-4 s) %.4f m, dt = 1e-4 s %.4f m (%+.2f %%)\n", cfl,
              fine, 100 * (cfl - fine) / fine);
  // Target 1 %; measured 2026-12-23 (the wedge's top row of water kept, the lattice on its front
  // face) 0.2928 vs 0.2946 m (-0.61 %), within the scatter of steps 5 % apart (about 1 %), so held
  // at the guard (3 %); the report's 2.5e-4 s row and the l0 = 0.01 m comparison still miss 1 %
  // (docs/validation.md, "The gap at the wedge's front face, the water on its top").
  EXPECT_NEAR(cfl, fine, testing::tolerance("heinrich_submarine", "step_independence", "guard") * fine);
}

}  // namespace
}  // namespace mpsdem
