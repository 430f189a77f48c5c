// The close-packed starts (numerics.initial_arrangement = "hexagonal" in 2D, "fcc" in 3D): the water
// filled on the close-packed lattice of l0^D per particle, and n0 measured on that lattice, so that
// an interior particle starts exactly at n0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "mpsdem/coupling/simulation.hpp"
#include "mpsdem/mps/kernel.hpp"
#include "mpsdem/mps/lattice_constants.hpp"
#include "mpsdem/probes/probes.hpp"
#include "mpsdem/setup/read_case.hpp"
#include "mpsdem/setup/scene.hpp"
#include "support/case_text.hpp"

namespace mpsdem {
namespace {

TEST(HexagonalStart, NumberDensityOfTheLattice) {
  // Within 2.1 l0: six neighbours at a = sqrt(2 / sqrt 3) l0 and six at sqrt(3) a (2 a = 2.149 l0
  // lies outside); eq. 3's W = re / (0.85 r + 0.15 re) - 1.
  const double l0 = 0.01, re = 2.1 * l0;
  const double a = std::sqrt(2.0 / std::sqrt(3.0)) * l0;
  auto w = [&](double r) { return re / (0.85 * r + 0.15 * re) - 1.0; };
  const double expected = 6.0 * w(a) + 6.0 * w(std::sqrt(3.0) * a);
  EXPECT_NEAR(lattice_constants<2>(l0, re, FluidArrangement::Hexagonal).n0, expected, 1e-12);
  EXPECT_NEAR(hexagonal_spacing(l0).along * hexagonal_spacing(l0).between, l0 * l0, 1e-18);
}

TEST(HexagonalStart, TheWaterStartsAtItsNumberDensity) {
  const std::string text = testing::case_head_2d(0.01, "initial_arrangement = \"hexagonal\"") +
                           testing::open_tank_2d(0.4, 0.5, 0.3);
  const Scene<2> scene = build_scene(read_case<2>(toml::parse(text)));
  const auto& ps = scene.particles;
  const double l0 = 0.01;
  const Kernel w{2.1 * l0};
  // The particle nearest the middle of the water: six neighbours at the lattice spacing, and n0.
  std::size_t mid = ps.fluid_begin;
  for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
    if ((ps.x[i] - Vec<2>(0.2, 0.15)).norm() < (ps.x[mid] - Vec<2>(0.2, 0.15)).norm()) mid = i;
  }
  double n = 0.0, nearest = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < ps.size(); ++j) {
    if (j == mid) continue;
    const double r = (ps.x[j] - ps.x[mid]).norm();
    n += w(r);
    nearest = std::min(nearest, r);
  }
  EXPECT_NEAR(nearest, hexagonal_spacing(l0).along, 1e-12);
  EXPECT_NEAR(n, scene.spec.mps.n0(), 1e-9);
  // l0^2 per particle: the count within a row's share of the region's area (0.12 m^2 = 1200 l0^2).
  const double fluid = static_cast<double>(ps.size() - ps.fluid_begin);
  EXPECT_NEAR(fluid, 1200.0, 0.03 * 1200.0);
}

TEST(FccStart, NumberDensityOfTheLattice) {
  // Around a node of the face-centred cubic lattice with l0^3 per particle (cube side
  // a = 4^(1/3) l0): shells at a / sqrt 2 (12 nodes, 1.12 l0), a (6, 1.59 l0), a sqrt(3/2) (24,
  // 1.94 l0) within 2.1 l0; a sqrt 2 (12, 2.24 l0) and a sqrt(5/2) (24, 2.51 l0) outside.
  const double l0 = 0.01, re = 2.1 * l0;
  const double a = std::cbrt(4.0) * l0;
  auto w = [&](double r) { return r < re ? re / (0.85 * r + 0.15 * re) - 1.0 : 0.0; };
  const double expected = 12.0 * w(a / std::sqrt(2.0)) + 6.0 * w(a) + 24.0 * w(a * std::sqrt(1.5)) +
                          12.0 * w(a * std::sqrt(2.0)) + 24.0 * w(a * std::sqrt(2.5));
  EXPECT_NEAR(lattice_constants<3>(l0, re, FluidArrangement::Fcc).n0, expected, 1e-12);
  EXPECT_NEAR(2.0 * fcc_step(l0), a, 1e-15);
}

// The fill fitted to the water's box: cells of the grid stretched to a whole number along each
// axis (0.4 m: 25 cells of 0.8 l0 where the undistorted step is 0.794 l0; 0.3 m: 19 of 0.789 l0),
// the nodes at their centres, n0 taken on that lattice.
TEST(FccStart, TheWaterStartsAtItsNumberDensityAndFillsItsBox) {
  const std::string text = testing::case_head_3d(0.02, "initial_arrangement = \"fcc\"") +
                           testing::box_tank_3d("[0.4, 0.4, 0.4]", "[0.4, 0.4, 0.3]");
  const Scene<3> scene = build_scene(read_case<3>(toml::parse(text)));
  const auto& ps = scene.particles;
  const double l0 = 0.02;
  const Vec<3> steps = scene.spec.mps.fcc_steps;
  EXPECT_NEAR(steps[0], 0.4 / 25.0, 1e-15);
  EXPECT_NEAR(steps[1], 0.4 / 25.0, 1e-15);
  EXPECT_NEAR(steps[2], 0.3 / 19.0, 1e-15);
  const Kernel w{2.1 * l0};
  const Vec<3> middle(0.2, 0.2, 0.15);
  std::size_t mid = ps.fluid_begin;
  double lowest = std::numeric_limits<double>::infinity(), nearest_wall_x = lowest;
  for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
    if ((ps.x[i] - middle).norm() < (ps.x[mid] - middle).norm()) mid = i;
    lowest = std::min(lowest, ps.x[i][2]);
    nearest_wall_x = std::min(nearest_wall_x, 0.4 - ps.x[i][0]);
  }
  double n = 0.0;
  for (std::size_t j = 0; j < ps.size(); ++j) {
    if (j != mid) n += w((ps.x[j] - ps.x[mid]).norm());
  }
  EXPECT_NEAR(n, scene.spec.mps.n0(), 1e-9);
  EXPECT_NEAR(lowest, 0.5 * steps[2], 1e-12);          // half a cell over the floor
  EXPECT_NEAR(nearest_wall_x, 0.5 * steps[0], 1e-12);  // and from the far wall
  // Each particle 2 hx hy hz: the count times that is the box's volume, 0.048 m^3 (25 x 25 x 19
  // cells, every other node: 5,938 particles).
  const double fluid = static_cast<double>(ps.size() - ps.fluid_begin);
  EXPECT_EQ(ps.size() - ps.fluid_begin, 5938u);
  EXPECT_NEAR(fluid * 2.0 * steps.prod(), 0.048, 0.001 * 0.048);
  EXPECT_DOUBLE_EQ(scene.spec.mps.particle_volume(), 2.0 * steps.prod());  // 1.0 % over l0^3
}

// The cell counts are chosen for a particle volume near l0^3, the walls' own: in a box of ten
// spacings, 12.6 undistorted steps per side, rounding each axis (13 cells) would give 0.910 l0^3 and
// the square floor would read 9 % under-full against the fill's n0; 13 x 13 x 12 gives 0.986 l0^3.
TEST(FccStart, TheFitKeepsTheParticleVolumeNearTheWalls) {
  const std::string text = testing::case_head_3d(0.01, "initial_arrangement = \"fcc\"") +
                           testing::box_tank_3d("[0.1, 0.1, 0.15]", "[0.1, 0.1, 0.1]");
  const CaseSpec<3> spec = read_case<3>(toml::parse(text));
  EXPECT_NEAR(spec.mps.fcc_steps[0], 0.1 / 13.0, 1e-15);
  EXPECT_NEAR(spec.mps.fcc_steps[1], 0.1 / 13.0, 1e-15);
  EXPECT_NEAR(spec.mps.fcc_steps[2], 0.1 / 12.0, 1e-15);
  EXPECT_NEAR(spec.mps.particle_volume() / 1e-6, 0.9862, 1e-4);
}

// The number-density wave gauge's threshold is half the bulk's density, which on the stretched fill
// is set by its particles' volume, not l0^3: at rest it reads the box's 0.3 m (0.30041 m; with the
// l0^3 threshold, 1.0 % too high here, 0.30017 m: the volume matters little to a gauge at rest).
TEST(FccStart, TheWaveGaugeReadsTheFittedFillsLevel) {
  const std::string text = testing::case_head_3d(0.02, "initial_arrangement = \"fcc\"") +
                           testing::box_tank_3d("[0.4, 0.4, 0.4]", "[0.4, 0.4, 0.3]") + R"(
[[probes]]
type = "wave_gauge"
position = [0.2, 0.2]
)";
  const Scene<3> scene = build_scene(read_case<3>(toml::parse(text)));
  const auto& gauge = scene.spec.probes.at(0);
  const double level = probe_surface_by_density(scene.particles, gauge.position, gauge.radius, gauge.surface_density);
  std::printf("fitted fcc fill, gauge at rest %.5f m (water 0.3 m)\n", level);
  EXPECT_NEAR(level, 0.3, 0.05 * 0.02);
}

// A case that places the lattice itself (lattice_origin or lattice_anchor) gets the undistorted one.
TEST(FccStart, PlacedByTheCaseTheLatticeIsNotStretched) {
  const std::string text =
      testing::case_head_3d(0.02, "initial_arrangement = \"fcc\"\nlattice_anchor = [0.0, 0.0, 0.0]") +
      testing::box_tank_3d("[0.4, 0.4, 0.4]", "[0.4, 0.4, 0.3]");
  const CaseSpec<3> spec = read_case<3>(toml::parse(text));
  EXPECT_TRUE(spec.mps.fcc_steps.isZero());
  EXPECT_NEAR(spec.mps.particle_volume(), 0.02 * 0.02 * 0.02, 1e-18);
  EXPECT_NEAR(spec.mps.n0(), lattice_constants<3>(0.02, 2.1 * 0.02, FluidArrangement::Fcc).n0, 1e-12);
}

// The fcc lattice is free of growing shear modes only near the default re_density (zone_scan in
// tools/lattice_shear_stability.py: 1.95-2.15 l0; +0.09 p/(rho l0^2) at 2.4): a run elsewhere is warned.
TEST(FccStart, ARadiusWhereTheLatticeBucklesIsWarned) {
  auto warned = [](const std::string& re) {
    const std::string text =
        // cg-ic: the default AMG goes through hypre and starts Open MPI, whose start-up leaks
        // (scripts/sanitize runs the unit tests with leak checks on).
        testing::case_head_3d(0.05, "initial_arrangement = \"fcc\"\npressure_solver = \"cg-ic\"\nre_density = " + re) +
        testing::box_tank_3d("[0.4, 0.4, 0.4]", "[0.4, 0.4, 0.2]");
    const Simulation<3> sim(build_scene(read_case<3>(toml::parse(text))));
    for (const auto& w : sim.warnings())
      if (w.find("initial_arrangement = \"fcc\" with re_density") != std::string::npos) return true;
    return false;
  };
  EXPECT_FALSE(warned("2.1"));
  EXPECT_TRUE(warned("2.4"));
  EXPECT_TRUE(warned("1.9"));
}

}  // namespace
}  // namespace mpsdem
