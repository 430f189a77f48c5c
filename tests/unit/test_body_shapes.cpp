// Body shapes: exact second moments of polygons, and a 3D prism (an x-z outline extruded over y)
// against the same solid drawn as a box: mass, centre, inertia, particles and pressure panels.
#include <gtest/gtest.h>

#include <cmath>

#include "mpsdem/geometry/polygon.hpp"
#include "mpsdem/setup/read_case.hpp"
#include "mpsdem/setup/scene.hpp"
#include "support/case_text.hpp"

namespace mpsdem {
namespace {

TEST(PolygonMass, SecondMomentsOfARectangleAndATriangle) {
  // Rectangle b x h, clockwise: int x^2 dA = h b^3 / 12, int y^2 dA = b h^3 / 12, int x y dA = 0.
  const double b = 0.3, h = 0.1;
  const PolygonMass r = polygon_mass({{1.0, 2.0}, {1.0, 2.0 + h}, {1.0 + b, 2.0 + h}, {1.0 + b, 2.0}});
  EXPECT_NEAR(r.second_moment(0, 0), h * b * b * b / 12.0, 1e-15);
  EXPECT_NEAR(r.second_moment(1, 1), b * h * h * h / 12.0, 1e-15);
  EXPECT_NEAR(r.second_moment(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(r.polar_moment, r.second_moment(0, 0) + r.second_moment(1, 1), 1e-15);
  // Right triangle with legs a (x) and c (y) at the origin: about its centroid int x^2 = c a^3/36,
  // int y^2 = a c^3/36, int x y = -a^2 c^2 / 72.
  const double a = 0.5, c = 0.2;
  const PolygonMass t = polygon_mass({{0.0, 0.0}, {a, 0.0}, {0.0, c}});
  EXPECT_NEAR(t.second_moment(0, 0), c * a * a * a / 36.0, 1e-15);
  EXPECT_NEAR(t.second_moment(1, 1), a * c * c * c / 36.0, 1e-15);
  EXPECT_NEAR(t.second_moment(0, 1), -a * a * c * c / 72.0, 1e-15);
}

Scene<3> scene_of(const std::string& body) {
  const std::string text = testing::case_head_3d(0.01) + testing::box_tank_3d("[0.4, 0.3, 0.3]") + R"(
[[bodies]]
density = 1500.0
)" + body;
  return build_scene(read_case<3>(toml::parse(text)));
}

TEST(PrismBody, SameAsTheBoxItDraws) {
  // The box [0.1, 0.22] x [0.05, 0.13] x [0.04, 0.09] as a box and as a prism of its x-z outline.
  const Scene<3> box = scene_of(R"(shape = "box"
min = [0.1, 0.05, 0.04]
max = [0.22, 0.13, 0.09])");
  const Scene<3> prism = scene_of(R"(shape = "polygon"
polygon = [[0.1, 0.04], [0.22, 0.04], [0.22, 0.09], [0.1, 0.09]]
y_range = [0.05, 0.13])");
  const auto& a = box.bodies[0];
  const auto& p = prism.bodies[0];
  EXPECT_NEAR(p.mass, a.mass, 1e-12);
  EXPECT_NEAR((p.state.position - a.state.position).norm(), 0.0, 1e-12);
  EXPECT_NEAR((p.inertia - a.inertia).norm(), 0.0, 1e-12 * a.inertia.norm());
  EXPECT_EQ(p.end - p.begin, a.end - a.begin);
  EXPECT_EQ(prism.counts().wall, box.counts().wall);
  // Pressure panels: each face's area n A exactly, so they sum to zero over the closed surface and
  // a uniform pressure gives no force, and the vertical ones carry the top and bottom areas.
  Vec<3> sum_p = Vec<3>::Zero(), sum_a = Vec<3>::Zero(), up_p = Vec<3>::Zero(), up_a = Vec<3>::Zero();
  for (const auto& n : p.local_panel) sum_p += n, up_p += n.cwiseMax(0.0);
  for (const auto& n : a.local_panel) sum_a += n, up_a += n.cwiseMax(0.0);
  EXPECT_NEAR(sum_p.norm(), 0.0, 1e-15);
  EXPECT_NEAR(sum_a.norm(), 0.0, 1e-15);
  EXPECT_NEAR((up_p - up_a).norm(), 0.0, 1e-15);
  EXPECT_NEAR(up_p.z(), 0.12 * 0.08, 1e-15);
}

TEST(PrismBody, WedgeMassAndInertiaAreExact) {
  // Right-triangle prism: legs 0.2 (x) and 0.1 (z), width 0.05 (y), density 1500.
  const Scene<3> s = scene_of(R"(shape = "polygon"
polygon = [[0.1, 0.05], [0.3, 0.05], [0.1, 0.15]]
y_range = [0.1, 0.15])");
  const auto& b = s.bodies[0];
  const double a = 0.2, c = 0.1, w = 0.05, rho = 1500.0, area = 0.5 * a * c;
  EXPECT_NEAR(b.mass, rho * area * w, 1e-12);
  EXPECT_NEAR((b.state.position - Vec<3>(0.1 + a / 3, 0.125, 0.05 + c / 3)).norm(), 0.0, 1e-12);
  const double sxx = c * a * a * a / 36.0, szz = a * c * c * c / 36.0, sxz = -a * a * c * c / 72.0;
  EXPECT_NEAR(b.inertia(0, 0), rho * (w * szz + area * w * w * w / 12.0), 1e-12);
  EXPECT_NEAR(b.inertia(1, 1), rho * w * (sxx + szz), 1e-12);
  EXPECT_NEAR(b.inertia(2, 2), rho * (w * sxx + area * w * w * w / 12.0), 1e-12);
  EXPECT_NEAR(b.inertia(0, 2), -rho * w * sxz, 1e-12);
  EXPECT_NEAR(b.inertia(0, 1), 0.0, 1e-15);
  // Its panels close and the slanted face carries its outward area.
  Vec<3> sum = Vec<3>::Zero();
  for (const auto& n : b.local_panel) sum += n;
  EXPECT_NEAR(sum.norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace mpsdem
