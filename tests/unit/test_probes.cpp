// The velocity probe, the wall-force probe's pair sum, the run-up probe and the wave gauges, on particles
// placed by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "mpsdem/probes/probes.hpp"
#include "mpsdem/setup/read_case.hpp"
#include "support/case_text.hpp"

namespace mpsdem {
namespace {

TEST(VelocityProbe, KernelWeightedMeanOfTheFluidNearby) {
  const double h = 0.01;
  ParticleSet<2> ps;
  ps.add(Vec<2>(0.0, 0.0), Kind::Wall, kNoBody, Vec<2>(0.0, 1.0));  // solids do not count
  ps.v.back() = Vec<2>(5.0, 5.0);
  ps.fluid_begin = ps.size();
  ps.add(Vec<2>(0.0, h), Kind::Fluid);
  ps.v.back() = Vec<2>(1.0, 0.0);
  ps.add(Vec<2>(0.0, 2.0 * h), Kind::Fluid);
  ps.v.back() = Vec<2>(0.0, 2.0);
  ps.add(Vec<2>(0.0, 9.0 * h), Kind::Fluid);  // beyond the radius
  ps.v.back() = Vec<2>(7.0, 7.0);
  const Vec<2> point(0.0, 0.5 * h);
  const double radius = 2.1 * h;
  const Kernel w{radius};
  const double w1 = w(0.5 * h), w2 = w(1.5 * h);
  const Vec<2> u = probe_velocity(ps, point, radius);
  EXPECT_NEAR(u.x(), w1 * 1.0 / (w1 + w2), 1e-14);
  EXPECT_NEAR(u.y(), w2 * 2.0 / (w1 + w2), 1e-14);
  const Vec<2> dry = probe_velocity(ps, Vec<2>(1.0, 1.0), radius);
  EXPECT_TRUE(std::isnan(dry.x()) && std::isnan(dry.y()));
}

TEST(WallForceProbe, ReactionToTheFluidsPairsWithTheWall) {
  // grad p_i of eq. 4 as -D^T p: d/n0 sum_j (p_i + p_j) r_ij W / r^2, a dummy's p_j taken as 0.
  // The wall receives V times each of its pairs' share.
  const double h = 0.01, re = 2.1 * h, n0 = 5.0;
  ParticleSet<2> ps;
  ps.add(Vec<2>(h, 0.0), Kind::Wall, kNoBody, Vec<2>(-1.0, 0.0));
  ps.p.back() = 50.0;
  ps.add(Vec<2>(2.0 * h, 0.5 * h), Kind::Dummy, kNoBody, Vec<2>(-1.0, 0.0), 0);
  ps.p.back() = 50.0;  // carries its wall particle's pressure (for output); not in -D^T p
  ps.fluid_begin = ps.size();
  ps.add(Vec<2>(0.0, 0.0), Kind::Fluid);
  ps.p.back() = 100.0;
  ps.add(Vec<2>(-3.0 * h, 0.0), Kind::Fluid);  // out of reach of the wall
  ps.p.back() = 1000.0;
  PointGrid<2> grid(re);
  grid.insert(ps.x[0], 0);
  grid.insert(ps.x[1], 1);
  const Kernel w{re};
  const double volume = h * h;
  const Vec<2> r1(h, 0.0), r2(2.0 * h, 0.5 * h);
  const Vec<2> expected = volume * 2.0 / n0 *
                          ((100.0 + 50.0) * w(r1.norm()) / r1.squaredNorm() * r1 +
                           (100.0 + 0.0) * w(r2.norm()) / r2.squaredNorm() * r2);
  const auto reach = bounding_box(ps, {0, 1}, re);
  const Vec<2> f = probe_wall_force(ps, grid, reach, w, n0, volume);
  EXPECT_NEAR(f.x(), expected.x(), 1e-12);
  EXPECT_NEAR(f.y(), expected.y(), 1e-12);
  EXPECT_GT(f.x(), 0.0);  // the water pushes the wall away from it
  // The paper's operator lets the dummies carry their wall particle's pressure in eq. 4.
  const Vec<2> with_dummy = probe_wall_force(ps, grid, reach, w, n0, volume, true);
  EXPECT_NEAR(with_dummy.x() - f.x(), volume * 2.0 / n0 * 50.0 * w(r2.norm()) / r2.squaredNorm() * r2.x(), 1e-12);
}

TEST(RunUpProbe, HighestFluidNearTheWallsParticles) {
  // A 45 degree beach as one layer of wall particles; water on it, and a drop above it too far out.
  const double h = 0.01;
  Scene<2> scene;
  scene.spec.mps.spacing = h;
  auto& ps = scene.particles;
  for (int k = 0; k < 20; ++k) {
    ps.add(Vec<2>(k * h, k * h - 0.5 * h), Kind::Wall, kNoBody, Vec<2>(-1.0, 1.0).normalized());
    scene.fixed_wall_of.push_back(0);
  }
  ps.add(Vec<2>(0.3, -0.2), Kind::Wall, kNoBody, Vec<2>(0.0, 1.0));  // another wall's particle
  scene.fixed_wall_of.push_back(1);
  ps.fluid_begin = ps.size();
  ps.add(Vec<2>(0.05, 0.06), Kind::Fluid);  // 0.011 m from the beach particle at (0.06, 0.055): reached
  ps.add(Vec<2>(0.02, 0.03), Kind::Fluid);
  ps.add(Vec<2>(0.08, 0.12), Kind::Fluid);  // higher, but 0.028 m from the beach: out of reach
  ps.add(Vec<2>(0.3, -0.19), Kind::Fluid);  // by the other wall
  const RunUpProbe<2> beach(scene, 0, nullptr, 1.5 * h);
  EXPECT_DOUBLE_EQ(beach.elevation(ps), 0.06 + 0.5 * h);
  const std::pair<Vec<2>, Vec<2>> low{Vec<2>(-1.0, -1.0), Vec<2>(0.03, 0.03)};
  EXPECT_DOUBLE_EQ(RunUpProbe<2>(scene, 0, &low, 1.5 * h).elevation(ps), 0.03 + 0.5 * h);
  ps.x[ps.fluid_begin] = Vec<2>(0.5, 0.5);
  ps.x[ps.fluid_begin + 1] = Vec<2>(0.5, 0.5);
  EXPECT_TRUE(std::isnan(beach.elevation(ps)));  // dry beach
}

// The weight's closed-form integral against the mean over a cell of the lattice sum it stands for.
TEST(KernelIntegral, MeanOfTheLatticeSumOverSpace) {
  const double l0 = 0.01;
  const Kernel w{3.0 * l0};
  double mean2 = 0.0, mean3 = 0.0;
  const int samples = 8, reach = 4;
  for (int a = 0; a < samples; ++a)
    for (int b = 0; b < samples; ++b) {
      const Vec<2> r2((a + 0.5) / samples * l0, (b + 0.5) / samples * l0);
      for (int i = -reach; i <= reach; ++i)
        for (int j = -reach; j <= reach; ++j) mean2 += w((Vec<2>(i * l0, j * l0) - r2).norm());
      for (int c = 0; c < samples; ++c) {
        const Vec<3> r3(r2.x(), r2.y(), (c + 0.5) / samples * l0);
        for (int i = -reach; i <= reach; ++i)
          for (int j = -reach; j <= reach; ++j)
            for (int k = -reach; k <= reach; ++k) mean3 += w((Vec<3>(i * l0, j * l0, k * l0) - r3).norm());
      }
    }
  mean2 /= samples * samples;
  mean3 /= samples * samples * samples;
  EXPECT_NEAR(mean2 / (w.integral<2>() / (l0 * l0)), 1.0, 2e-3);
  EXPECT_NEAR(mean3 / (w.integral<3>() / (l0 * l0 * l0)), 1.0, 2e-3);
}

// Water on a square lattice filling 0 <= y <= H (particles at the cells' centres); the number-density
// gauge finds the cells' top edge, at a column and between two, and does not jump when a particle
// crosses the strip the highest-particle gauge looks into.
TEST(WaveGauge, NumberDensitySurfaceOfALattice) {
  const double l0 = 0.01, H = 0.2, radius = 3.0 * l0;
  const double threshold = 0.5 * Kernel{radius}.integral<2>() / (l0 * l0);
  ParticleSet<2> ps;
  ps.fluid_begin = 0;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 20; ++j) ps.add(Vec<2>((i + 0.5) * l0, (j + 0.5) * l0), Kind::Fluid);
  const double at_column = probe_surface_by_density(ps, Vec<2>(0.305, 0.0), radius, threshold);
  const double between = probe_surface_by_density(ps, Vec<2>(0.30, 0.0), radius, threshold);
  std::printf("lattice surface at a column %.6f, between %.6f (H = %.3f)\n", at_column, between, H);
  EXPECT_NEAR(at_column, H, 0.05 * l0);
  EXPECT_NEAR(between, H, 0.05 * l0);
  // One top particle raised by half a spacing, then moved across the highest-particle gauge's edge
  // (half_width l0 from the gauge at x = 0.305): that gauge jumps by the raise, this one barely moves.
  const std::size_t top = 33 * 20 + 19;  // column i = 33 (x = 0.335), top row
  ps.x[top] += Vec<2>(0.0, 0.5 * l0);
  ps.x[top].x() = 0.305 + l0 * (1.0 - 1e-6);
  const double inside = probe_surface_by_density(ps, Vec<2>(0.305, 0.0), radius, threshold);
  const double highest_inside = probe_elevation(ps, Vec<2>(0.305, 0.0), l0);
  ps.x[top].x() = 0.305 + l0 * (1.0 + 1e-6);
  const double outside = probe_surface_by_density(ps, Vec<2>(0.305, 0.0), radius, threshold);
  const double highest_outside = probe_elevation(ps, Vec<2>(0.305, 0.0), l0);
  EXPECT_NEAR(highest_inside - highest_outside, 0.5 * l0, 1e-12);
  EXPECT_LT(std::abs(inside - outside), 1e-4 * l0);
  // A lone drop above the water does not count; no water at all reads NaN.
  ps.add(Vec<2>(0.305, H + 0.05), Kind::Fluid);
  EXPECT_NEAR(probe_surface_by_density(ps, Vec<2>(0.305, 0.0), radius, threshold), outside, 1e-9);
  EXPECT_TRUE(std::isnan(probe_surface_by_density(ps, Vec<2>(2.0, 0.0), radius, threshold)));
}

TEST(WaveGauge, NumberDensitySurfaceOfACubicLattice) {
  const double l0 = 0.01, H = 0.1, radius = 3.0 * l0;
  const double threshold = 0.5 * Kernel{radius}.integral<3>() / (l0 * l0 * l0);
  ParticleSet<3> ps;
  ps.fluid_begin = 0;
  for (int i = 0; i < 14; ++i)
    for (int j = 0; j < 14; ++j)
      for (int k = 0; k < 10; ++k) ps.add(Vec<3>((i + 0.5) * l0, (j + 0.5) * l0, (k + 0.5) * l0), Kind::Fluid);
  EXPECT_NEAR(probe_surface_by_density(ps, Vec<3>(0.075, 0.075, 0.0), radius, threshold), H, 0.05 * l0);
  EXPECT_NEAR(probe_surface_by_density(ps, Vec<3>(0.07, 0.07, 0.0), radius, threshold), H, 0.05 * l0);
}

// A wave gauge reads the number density unless told otherwise; its threshold is half the bulk's
// mean density at its radius (3 l0 by default); the highest-particle gauge keeps its half width.
TEST(WaveGauge, NumberDensityByDefault) {
  const double l0 = 0.02;
  const std::string text = testing::case_head_2d(l0) + testing::open_tank_2d(0.4, 0.5, 0.2) + R"(
[[probes]]
type = "wave_gauge"
x = 0.2
[[probes]]
type = "wave_gauge"
method = "number_density"
x = 0.2
radius = 0.08
[[probes]]
type = "wave_gauge"
method = "highest_particle"
x = 0.2
)";
  const auto spec = read_case<2>(toml::parse(text));
  ASSERT_EQ(spec.probes.size(), 3u);
  EXPECT_DOUBLE_EQ(spec.probes[0].radius, 3.0 * l0);
  EXPECT_NEAR(spec.probes[0].surface_density, 0.5 * Kernel{3.0 * l0}.integral<2>() / (l0 * l0), 1e-12);
  EXPECT_DOUBLE_EQ(spec.probes[0].surface_offset, 0.0);
  EXPECT_NEAR(spec.probes[1].surface_density, 0.5 * Kernel{0.08}.integral<2>() / (l0 * l0), 1e-12);
  EXPECT_DOUBLE_EQ(spec.probes[2].surface_density, 0.0);
  EXPECT_DOUBLE_EQ(spec.probes[2].radius, l0);
  EXPECT_DOUBLE_EQ(spec.probes[2].surface_offset, 0.5 * l0);
}

}  // namespace
}  // namespace mpsdem
