// The quasi-Gaussian mound (Enet & Grilli 2007): its shape, mass properties, particles and panels.
#include <gtest/gtest.h>

#include <cmath>

#include "mpsdem/geometry/mound.hpp"
#include "mpsdem/setup/read_case.hpp"
#include "mpsdem/setup/scene.hpp"
#include "support/case_text.hpp"

namespace mpsdem {
namespace {

Mound enet_grilli(bool half = false) {
  Mound m;
  m.length = 0.395;
  m.width = 0.680;
  m.thickness = 0.082;
  m.truncation = 0.717;
  m.half = half;
  return m;
}

TEST(Mound, ShapeHasItsThicknessAtTheCentreAndZeroOnTheRim) {
  const Mound m = enet_grilli();
  EXPECT_NEAR(m.height(0.0, 0.0), 0.082, 1e-12);
  EXPECT_NEAR(m.height(0.5 * m.length, 0.0), 0.0, 1e-12);
  EXPECT_NEAR(m.height(0.0, 0.5 * m.width), 0.0, 1e-12);
  EXPECT_EQ(m.height(0.3, 0.3), 0.0);
  // The gradient against central differences.
  const double e = 1e-6, x = 0.07, y = -0.11;
  const Vec<2> g = m.slope(x, y);
  EXPECT_NEAR(g.x(), (m.height(x + e, y) - m.height(x - e, y)) / (2 * e), 1e-7);
  EXPECT_NEAR(g.y(), (m.height(x, y + e) - m.height(x, y - e)) / (2 * e), 1e-7);
}

TEST(Mound, VolumeIsEnetAndGrillisAndTheHalfIsHalf) {
  // Enet & Grilli (2007) give V_b = 7.72e-3 m^3 for this slide.
  const MoundMass full = mound_mass(enet_grilli());
  EXPECT_NEAR(full.volume, 7.72e-3, 0.01 * 7.72e-3);
  EXPECT_NEAR(full.centroid.x(), 0.0, 1e-12);
  EXPECT_NEAR(full.centroid.y(), 0.0, 1e-12);
  EXPECT_GT(full.centroid.z(), 0.0);
  EXPECT_LT(full.centroid.z(), 0.5 * 0.082);
  const MoundMass half = mound_mass(enet_grilli(true));
  EXPECT_NEAR(half.volume, 0.5 * full.volume, 1e-9);
  EXPECT_GT(half.centroid.y(), 0.0);
  EXPECT_NEAR(half.centroid.z(), full.centroid.z(), 1e-7);  // the quadratures' sampling differs
  // No product of inertia (symmetric in x and y); the flat axis z has the largest moment.
  EXPECT_NEAR(full.volume_inertia(0, 1), 0.0, 1e-15);
  EXPECT_GT(full.volume_inertia(2, 2), full.volume_inertia(0, 0));
  EXPECT_GT(full.volume_inertia(2, 2), full.volume_inertia(1, 1));
}

TEST(Mound, ParticlesFillItAndPanelsCloseItsSurface) {
  const double l0 = 0.01;
  const Mound m = enet_grilli();
  const auto pts = mound_body_points(m, l0, 3);
  // Every particle inside; their cells make up its volume to within the staircase (a few %).
  int wall = 0;
  for (const auto& p : pts) {
    EXPECT_TRUE(m.inside(p.x, 1e-12));
    if (p.layer == 0) {
      ++wall;
      EXPECT_NEAR(p.normal.norm(), 1.0, 1e-12);
    }
  }
  EXPECT_GT(wall, 0);
  EXPECT_NEAR(pts.size() * l0 * l0 * l0, mound_mass(m).volume, 0.08 * mound_mass(m).volume);
  const auto panel = mound_panels(m, pts, l0);
  Vec<3> sum = Vec<3>::Zero();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (pts[k].layer != 0) {
      EXPECT_EQ(panel[k].norm(), 0.0);
    }
    sum += panel[k];
  }
  EXPECT_LT(sum.norm(), 1e-12) << sum.transpose();  // a closed surface
}

TEST(Mound, HalfKeepsOnlyItsSideAndLeavesTheCutFaceOpen) {
  const double l0 = 0.01;
  const Mound m = enet_grilli(true);
  const auto pts = mound_body_points(m, l0, 3);
  for (const auto& p : pts) EXPECT_GT(p.x.y(), 0.0);
  const auto panel = mound_panels(m, pts, l0);
  Vec<3> sum = Vec<3>::Zero();
  for (const auto& a : panel) sum += a;
  EXPECT_NEAR(sum.x(), 0.0, 1e-12);
  EXPECT_NEAR(sum.z(), 0.0, 1e-12);
  // The cut face, which has no panels, is what is missing: its area, the section h(x, 0).
  double cut = 0.0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) cut += m.height(-0.5 * m.length + (i + 0.5) * m.length / n, 0.0) * m.length / n;
  EXPECT_NEAR(sum.y(), cut, 0.03 * cut);
  EXPECT_FALSE(m.inside(Vec<3>(0.0, -0.01, 0.01), 0.0));
  EXPECT_TRUE(m.inside(Vec<3>(0.0, 0.01, 0.01), 0.0));
}

// A mound as a body of a case: turned onto a 15 degree plane about its base's centre, under water.
TEST(MoundBody, PlacedTurnedAndCutOutOfTheWater) {
  const std::string text = testing::case_head_3d(0.02) + testing::box_tank_3d("[0.8, 0.8, 0.4]", "[0.8, 0.8, 0.3]") + R"(
[[bodies]]
shape = "mound"
base_centre = [0.4, 0.4, 0.1]
length = 0.395
width = 0.680
thickness = 0.082
rotation_angle = 15.0
rotation_axis = [0.0, 1.0, 0.0]
density = 2000.0
)";
  const Scene<3> scene = build_scene(read_case<3>(toml::parse(text)));
  ASSERT_EQ(scene.bodies.size(), 1u);
  const auto& body = scene.bodies[0];
  const Mound m = enet_grilli();
  const MoundMass mm = mound_mass(m);
  EXPECT_NEAR(body.mass, 2000.0 * mm.volume, 1e-9);
  // The centre of mass on the turned normal through the base's centre: (sin 15, 0, cos 15) z_c.
  const double a = 15.0 * std::acos(-1.0) / 180.0;
  EXPECT_NEAR((body.state.position - (Vec<3>(0.4, 0.4, 0.1) + mm.centroid.z() * Vec<3>(std::sin(a), 0.0, std::cos(a)))).norm(),
              0.0, 1e-12);
  // Every body particle inside the turned mound; no fluid inside it, none within half a spacing.
  const auto& ps = scene.particles;
  const Mat<3> r = body.rotation();
  auto local = [&](const Vec<3>& x) { return Vec<3>(r.transpose() * (x - Vec<3>(0.4, 0.4, 0.1))); };
  for (std::size_t i = body.begin; i < body.end; ++i) EXPECT_TRUE(m.inside(local(ps.x[i]), 1e-9));
  double nearest = 1e9;
  for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
    EXPECT_FALSE(m.inside(local(ps.x[i]), 0.0)) << ps.x[i].transpose();
    for (std::size_t j = body.begin; j < body.end; ++j) nearest = std::min(nearest, (ps.x[i] - ps.x[j]).norm());
  }
  EXPECT_GE(nearest, 0.5 * 0.02 * (1.0 - 1e-6));
  // The panels, turned with the body, still close its surface.
  Vec<3> sum = Vec<3>::Zero();
  for (const auto& n : body.local_panel) sum += r * n;
  EXPECT_LT(sum.norm(), 1e-12);
}

}  // namespace
}  // namespace mpsdem
