// The still water's start (coupling/settling.hpp): the fluid's velocities decay as
// du/dt = -u / settle_damping_time over the part of each step before settle_until, and not after.
#include <gtest/gtest.h>

#include <cmath>

#include "mpsdem/coupling/settling.hpp"

namespace mpsdem {
namespace {

TEST(Settling, DampsOnlyThePartOfAStepBeforeItsEnd) {
  TimeSpec s;
  s.settle_until = 0.2;
  s.settle_damping_time = 5e-3;
  EXPECT_DOUBLE_EQ(settling_factor(s, 0.0, 1e-3), std::exp(-0.2));
  // A step straddling the end is damped for the time before it only.
  EXPECT_DOUBLE_EQ(settling_factor(s, 0.1995, 1e-3), std::exp(-0.1));
  EXPECT_DOUBLE_EQ(settling_factor(s, 0.2, 1e-3), 1.0);
  EXPECT_DOUBLE_EQ(settling_factor(s, 0.5, 1e-3), 1.0);
  // Steps of any size damp the same over the same time (the decay is integrated exactly).
  double a = 1.0, b = 1.0;
  for (int k = 0; k < 200; ++k) a *= settling_factor(s, k * 1e-3, 1e-3);
  for (int k = 0; k < 40; ++k) b *= settling_factor(s, k * 5e-3, 5e-3);
  EXPECT_NEAR(a, std::exp(-0.2 / 5e-3), 1e-25);
  EXPECT_NEAR(a / b, 1.0, 1e-12);
  TimeSpec none;  // no settling by default
  EXPECT_DOUBLE_EQ(settling_factor(none, 0.0, 1e-3), 1.0);
}

TEST(Settling, DampsTheFluidAndLeavesTheSolids) {
  ParticleSet<2> ps;
  ps.add(Vec<2>(0.0, 0.0), Kind::Wall);
  ps.add(Vec<2>(0.0, 0.1), Kind::Fluid);
  ps.add(Vec<2>(0.0, 0.2), Kind::Fluid);
  ps.fluid_begin = 1;  // the layout contract: solids first
  for (auto& v : ps.v) v = Vec<2>(1.0, -2.0);
  damp_fluid_velocities(ps, 0.5);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double f = i < ps.fluid_begin ? 1.0 : 0.5;
    EXPECT_DOUBLE_EQ(ps.v[i].x(), f) << i;
    EXPECT_DOUBLE_EQ(ps.v[i].y(), -2.0 * f) << i;
  }
}

}  // namespace
}  // namespace mpsdem
