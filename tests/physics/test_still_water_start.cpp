// Still water in 3D from a cold start (NUMERICS: the lattice the water starts on). Under its own
// weight the cubic lattice buckles in shear and re-packs, and the potential energy it releases
// stays in the water as particle-scale motion (~0.1 m/s in a tank 0.4 m deep; no viscosity at this
// scale takes it out); the face-centred cubic start (numerics.initial_arrangement = "fcc") has no
// such mode. docs/validation.md, "A close-packed start in 3D".
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "mpsdem/coupling/simulation.hpp"
#include "mpsdem/setup/read_case.hpp"
#include "support/case_text.hpp"
#include "support/run_case.hpp"

namespace mpsdem {
namespace {

struct StillWater {
  double mean_speed = 0.0;  // fluid particles' mean speed over 0.4-0.6 s [m/s]
  std::size_t fluid_start = 0, fluid_end = 0;
};

StillWater run_still_tank(const std::string& arrangement) {
  // 1.0 x 0.5 m, 0.4 m deep at l0 = 0.05 m (8 layers; 1,600 particles on the cubic lattice), no
  // settling: what the start itself leaves.
  const std::string text =
      testing::case_head_3d(0.05, "re_laplacian = 3.1\ninitial_arrangement = \"" + arrangement + "\"") +
      testing::box_tank_3d("[1.0, 0.5, 0.6]", "[1.0, 0.5, 0.4]");
  toml::table root = toml::parse(text);
  apply_overrides(root, {"time.end=0.6"});  // dt 1e-3 s
  Simulation<3> sim(build_scene(read_case<3>(root)));
  StillWater r;
  r.fluid_start = sim.particles().fluid_count();
  double sum = 0.0;
  long samples = 0;
  testing::run_until(sim, 0.6, [&](const Simulation<3>& s) {
    if (s.time() < 0.4) return;
    const auto& ps = s.particles();
    for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) sum += ps.v[i].norm();
    samples += static_cast<long>(ps.fluid_count());
  });
  r.mean_speed = sum / static_cast<double>(samples);
  r.fluid_end = sim.particles().fluid_count();
  return r;
}

TEST(StillWaterStart, TheFaceCentredCubicStartStaysQuieterThanTheCubic) {
  const StillWater cubic = run_still_tank("square");
  const StillWater fcc = run_still_tank("fcc");
  std::printf("mean speed over 0.4-0.6 s: cubic start %.4f m/s, fcc start %.4f m/s (ratio %.3f)\n",
              cubic.mean_speed, fcc.mean_speed, fcc.mean_speed / cubic.mean_speed);
  EXPECT_EQ(cubic.fluid_end, cubic.fluid_start);
  EXPECT_EQ(fcc.fluid_end, fcc.fluid_start);
  // Measured (2026-12-24): 0.132 m/s against 0.0285 m/s (0.22; 0.047 before the fcc fill was
  // fitted to the box, when its layers left gaps at the far walls). The cubic start's motion is
  // its buckling (it grows from 9 mm/s at 0.1 s); the fcc start's is the square walls' and the
  // surface's first adjustment, largest at the start and decaying.
  EXPECT_GT(cubic.mean_speed, 0.08);
  EXPECT_LT(fcc.mean_speed, 0.35 * cubic.mean_speed);
}

}  // namespace
}  // namespace mpsdem
