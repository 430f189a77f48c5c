// numerics.surface_pressure = "hydrostatic": the free-surface particles' pressure is that of the
// surface half a spacing out along their normal, rho g l0/2 under a level surface, 0 on a vertical one.
#include <gtest/gtest.h>

#include "mpsdem/mps/free_surface.hpp"
#include "mpsdem/mps/parameters.hpp"
#include "mpsdem/neighbors/neighbor_list.hpp"

namespace mpsdem {
namespace {

TEST(SurfacePressure, LevelSurfaceCarriesHalfASpacingOfWater) {
  MpsParameters<2> params;
  params.spacing = 0.01;
  params.gravity = Vec<2>(0.0, -9.81);
  params.finalize();
  const double h = params.spacing;
  // 16 x 10 lattice of water, the top row and the side columns flagged as free surface.
  ParticleSet<2> ps;
  ps.fluid_begin = 0;
  const int nx = 16, ny = 10;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) ps.add(Vec<2>((i + 0.5) * h, (j + 0.5) * h), Kind::Fluid);
  }
  auto at = [&](int i, int j) { return static_cast<std::size_t>(j * nx + i); };
  for (int i = 0; i < nx; ++i) ps.surface[at(i, ny - 1)] = 1;
  for (int j = 0; j < ny; ++j) ps.surface[at(0, j)] = ps.surface[at(nx - 1, j)] = 1;
  ps.p[at(5, 5)] = 123.0;  // an interior particle keeps its pressure
  NeighborSearch<2> search(params.w_density.re, 0.0);
  search.update(ps.x, true);
  prescribe_surface_pressure(ps, search.list(), params.w_density, 1000.0, params.gravity, 0.5 * h);
  const double level = 1000.0 * 9.81 * 0.5 * h;  // 49.05 Pa
  for (int i = 3; i < nx - 3; ++i) EXPECT_NEAR(ps.p[at(i, ny - 1)], level, 1e-9 * level) << "top row, column " << i;
  EXPECT_NEAR(ps.p[at(0, 4)], 0.0, 1e-9 * level);   // a vertical surface: the normal is horizontal
  EXPECT_NEAR(ps.p[at(nx - 1, 5)], 0.0, 1e-9 * level);
  const double corner = ps.p[at(0, ny - 1)];        // the normal tilts up by some 45 degrees
  EXPECT_GT(corner, 0.5 * level);
  EXPECT_LT(corner, 0.9 * level);
  EXPECT_EQ(ps.p[at(5, 5)], 123.0);
}

}  // namespace
}  // namespace mpsdem
