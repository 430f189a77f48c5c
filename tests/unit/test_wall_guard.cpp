// numerics.wall_guard: a fluid centre past a solid's layer of wall particles is put back onto the
// drawn surface and loses its velocity into the wall (relative to the wall); fluid in front of the
// wall particles is left to the pressure equation.
#include <gtest/gtest.h>

#include "mpsdem/mps/wall_guard.hpp"
#include "mpsdem/neighbors/neighbor_list.hpp"

namespace mpsdem {
namespace {

TEST(WallGuard, PutsACrossingParticleBackOnTheSurface) {
  const double h = 0.01;
  // A floor: wall particles at y = -h/2 (normal +y) over dummies at -3h/2, the surface at y = 0.
  ParticleSet<2> ps;
  for (int i = 0; i < 10; ++i) {
    ps.add(Vec<2>((i + 0.5) * h, -0.5 * h), Kind::Wall, kNoBody, Vec<2>(0.0, 1.0));
    ps.v.back() = Vec<2>(0.2, 0.0);  // a moving floor (a body's face)
  }
  for (int i = 0; i < 10; ++i) ps.add(Vec<2>((i + 0.5) * h, -1.5 * h), Kind::Dummy, kNoBody, Vec<2>(0.0, 1.0), i);
  ps.fluid_begin = ps.size();
  ps.add(Vec<2>(0.031, -0.7 * h), Kind::Fluid);   // past the wall particles, moving down and along
  ps.v.back() = Vec<2>(0.5, -0.3);
  ps.add(Vec<2>(0.052, -1.2 * h), Kind::Fluid);   // among the dummies
  ps.v.back() = Vec<2>(0.0, 0.1);                  // already leaving the wall: keeps its velocity
  ps.add(Vec<2>(0.075, 0.1 * h), Kind::Fluid);    // on the fluid side: untouched
  ps.v.back() = Vec<2>(0.0, -0.3);
  ps.add(Vec<2>(0.092, -0.3 * h), Kind::Fluid);   // behind the surface, in front of the wall particles: untouched
  ps.v.back() = Vec<2>(0.0, -0.3);
  const std::size_t f = ps.fluid_begin;
  NeighborSearch<2> search(2.1 * h, 0.0);
  search.update(ps.x, true);
  std::vector<std::size_t> by_solid;
  EXPECT_EQ(keep_fluid_off_walls(ps, search.list(), h, &by_solid), 2u);
  EXPECT_EQ(by_solid, (std::vector<std::size_t>{2}));  // both from the fixed walls
  EXPECT_NEAR(ps.x[f].y(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(ps.x[f].x(), 0.031);
  EXPECT_DOUBLE_EQ(ps.v[f].x(), 0.5);    // the tangential part stays
  EXPECT_NEAR(ps.v[f].y(), 0.0, 1e-15);  // the part into the wall is gone (the wall moves along x only)
  EXPECT_NEAR(ps.x[f + 1].y(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(ps.v[f + 1].y(), 0.1);
  EXPECT_DOUBLE_EQ(ps.x[f + 2].y(), 0.1 * h);
  EXPECT_DOUBLE_EQ(ps.v[f + 2].y(), -0.3);
  EXPECT_DOUBLE_EQ(ps.x[f + 3].y(), -0.3 * h);
}

TEST(WallGuard, CountsByTheSolidTheParticleWasPutBackFrom) {
  const double h = 0.01;
  // A fixed floor on the left, the face of body 1 on the right; one particle behind each, and one
  // more behind the body's face.
  ParticleSet<2> ps;
  for (int i = 0; i < 5; ++i) ps.add(Vec<2>((i + 0.5) * h, -0.5 * h), Kind::Wall, kNoBody, Vec<2>(0.0, 1.0));
  for (int i = 5; i < 10; ++i) ps.add(Vec<2>((i + 0.5) * h, -0.5 * h), Kind::Wall, 1, Vec<2>(0.0, 1.0));
  ps.fluid_begin = ps.size();
  for (double x : {0.021, 0.061, 0.081}) ps.add(Vec<2>(x, -0.7 * h), Kind::Fluid);
  NeighborSearch<2> search(2.1 * h, 0.0);
  search.update(ps.x, true);
  std::vector<std::size_t> by_solid;
  EXPECT_EQ(keep_fluid_off_walls(ps, search.list(), h, &by_solid), 3u);
  EXPECT_EQ(by_solid, (std::vector<std::size_t>{1, 0, 2}));  // [0] fixed walls, [1 + b] body b
  // Where, for the frames: each fluid particle once, and the wall particle each came back from.
  const std::size_t f = ps.fluid_begin;
  EXPECT_EQ(ps.put_back[f], 1u);
  EXPECT_EQ(ps.put_back[f + 1], 1u);
  EXPECT_EQ(ps.put_back[f + 2], 1u);
  std::vector<std::uint32_t> walls(ps.put_back.begin(), ps.put_back.begin() + static_cast<long>(f));
  EXPECT_EQ(walls, (std::vector<std::uint32_t>{0, 0, 1, 0, 0, 0, 1, 0, 1, 0}));
  keep_fluid_off_walls(ps, search.list(), h);  // now on the surfaces: nothing more to count
  EXPECT_EQ(ps.put_back[f], 1u);
}

TEST(WallGuard, LeavesParticlesBesideAConvexCornerAlone) {
  const double h = 0.01;
  // The end of a floor at x = 0.05: a particle beyond it, below the wall particles' level but not
  // in any wall particle's cell, is not behind the wall.
  ParticleSet<2> ps;
  for (int i = 0; i < 5; ++i) ps.add(Vec<2>((i + 0.5) * h, -0.5 * h), Kind::Wall, kNoBody, Vec<2>(0.0, 1.0));
  ps.fluid_begin = ps.size();
  ps.add(Vec<2>(0.052 + 0.5 * h, -0.7 * h), Kind::Fluid);
  NeighborSearch<2> search(2.1 * h, 0.0);
  search.update(ps.x, true);
  EXPECT_EQ(keep_fluid_off_walls(ps, search.list(), h), 0u);
}

}  // namespace
}  // namespace mpsdem
