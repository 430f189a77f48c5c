// The lattice-fit warning: a tank that is not a whole number of spacings long leaves a gap (or
// packs the fluid) at its far wall, which `mpsdem check` and `mpsdem run` report; a tank that fits,
// and a ramp meeting a wall, give no warning; a body's faces are checked as the walls' are; and
// lattice nodes on a body's outline get fluid, whatever the round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mpsdem/setup/lattice_fit.hpp"
#include "mpsdem/setup/read_case.hpp"
#include "support/case_text.hpp"

namespace mpsdem {
namespace {

std::vector<std::string> warnings_2d(const std::string& walls_and_water, double spacing,
                                     const std::string& numerics_extra = "") {
  const std::string text = testing::case_head_2d(spacing, numerics_extra) + walls_and_water;
  return lattice_fit_warnings(build_scene(read_case<2>(toml::parse(text))));
}

// A tank `length` long, 0.2 m of water filling it.
std::string tank(const std::string& length) {
  return R"(
[[walls]]
name = "tank"
points = [[0.0, 0.5], [0.0, 0.0], [)" + length + ", 0.0], [" + length + R"(, 0.5]]
[[fluid_regions]]
min = [0.0, 0.0]
max = [)" + length + R"(, 0.2]
)";
}

TEST(LatticeFit, ATankOfWholeSpacingsFits) { EXPECT_TRUE(warnings_2d(tank("0.4"), 0.01).empty()); }

TEST(LatticeFit, AGapAtTheFarWallIsReported) {
  // 0.4 m at l0 = 0.015 m is 26.7 spacings: the last node, 0.0075 + 26 * 0.015 = 0.3975 m, lies
  // 0.17 l0 from the face at x = 0.4 m (packed against it). At l0 = 0.016 m (25 spacings) it fits.
  const auto packed = warnings_2d(tank("0.4"), 0.015);
  ASSERT_EQ(packed.size(), 1u);
  EXPECT_NE(packed[0].find("wall 'tank'"), std::string::npos) << packed[0];
  EXPECT_NE(packed[0].find("x = 0.4 m"), std::string::npos) << packed[0];
  EXPECT_NE(packed[0].find("packed"), std::string::npos) << packed[0];
  EXPECT_TRUE(warnings_2d(tank("0.4"), 0.016).empty());
  // Half a spacing too long: a gap of 0.5 l0.
  const auto gap = warnings_2d(tank("0.405"), 0.01);
  ASSERT_EQ(gap.size(), 1u);
  EXPECT_NE(gap[0].find("0.5 l0 gap"), std::string::npos) << gap[0];
}

TEST(LatticeFit, ARampMeetingAWallIsNotAGap) {
  // Heinrich's layout: the slope from the top of the left wall down to the floor; the few fluid
  // particles between the slope and the wall are placed by the slope.
  const std::string ramp = R"(
[[walls]]
name = "tank"
points = [[0.0, 0.5], [0.0, 0.0], [0.8, 0.0], [0.8, 0.5]]
[[walls]]
name = "slope"
points = [[0.0, 0.3], [0.3, 0.0]]
[[fluid_regions]]
polygon = [[0.0, 0.3], [0.3, 0.0], [0.8, 0.0], [0.8, 0.3]]
)";
  EXPECT_TRUE(warnings_2d(ramp, 0.01).empty());
}

// A tank that fits at both spacings, with a block 0.1 m wide in the water (x = 0.21 to 0.31 m).
std::string tank_with_block() {
  return tank("0.4") + R"(
[[bodies]]
name = "block"
polygon = [[0.21, 0.02], [0.31, 0.02], [0.31, 0.16], [0.21, 0.16]]
density = 2000.0
)";
}

TEST(LatticeFit, ABodyFaceOffTheLatticeIsReportedAndTheAnchorFitsItAtAnySpacing) {
  // The block's sides lie on nodes at l0 = 0.02 m (cell centres at 0.01 + 0.02 k), so the water
  // stands 1 l0 off them, a 0.5 l0 gap; at l0 = 0.01 m the nodes 0.205 / 0.215 m fit them.
  const auto gap = warnings_2d(tank_with_block(), 0.02);
  ASSERT_EQ(gap.size(), 2u);
  for (const auto& w : gap) {
    EXPECT_NE(w.find("body 'block'"), std::string::npos) << w;
    EXPECT_NE(w.find("0.5 l0 gap"), std::string::npos) << w;
  }
  const auto names_face = [](const std::string& w, const char* face) { return w.find(face) != std::string::npos; };
  EXPECT_TRUE(names_face(gap[0], "x = 0.21 m") || names_face(gap[1], "x = 0.21 m"));
  EXPECT_TRUE(names_face(gap[0], "x = 0.31 m") || names_face(gap[1], "x = 0.31 m"));
  EXPECT_TRUE(warnings_2d(tank_with_block(), 0.01).empty());
  // The cells' corners through x = 0.21 m and the floor: the block fits at both spacings; at
  // 0.02 m the tank's end walls (0.21 and 0.19 m away: 10.5 and 9.5 spacings) then do not.
  const std::string anchor = "lattice_anchor = [0.21, 0.0]";
  EXPECT_TRUE(warnings_2d(tank_with_block(), 0.01, anchor).empty());
  const auto walls = warnings_2d(tank_with_block(), 0.02, anchor);
  ASSERT_EQ(walls.size(), 2u);
  for (const auto& w : walls) EXPECT_NE(w.find("wall 'tank'"), std::string::npos) << w;
}

// A body whose top face (y = 0.15 m) runs through lattice nodes: those nodes get fluid, as nodes on
// a wall's line do, whatever round-off the lattice's origin brings (anchors whole spacings apart
// give the same nodes, computed differently: before the outline's margin some were kept, some not).
TEST(LatticePlacement, NodesOnABodysOutlineGetFluidWhateverTheOrigin) {
  const std::string block = tank("0.4") + R"(
[[bodies]]
name = "block"
polygon = [[0.1, 0.04], [0.3, 0.04], [0.3, 0.15], [0.1, 0.15]]
density = 2000.0
)";
  std::size_t first = 0;
  for (const char* anchor : {"[0.0, 0.0]", "[0.52, 0.14]", "[-3.1, 7.3]", "[0.1, -0.06]"}) {
    const std::string text = testing::case_head_2d(0.02, std::string("lattice_anchor = ") + anchor) + block;
    const Scene<2> scene = build_scene(read_case<2>(toml::parse(text)));
    const auto& ps = scene.particles;
    std::size_t on_top = 0;
    for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
      on_top += std::abs(ps.x[i].y() - 0.15) < 1e-9 && ps.x[i].x() > 0.1 && ps.x[i].x() < 0.3;
    }
    EXPECT_EQ(on_top, 10u) << "anchor " << anchor;  // x = 0.11, 0.13, ..., 0.29 m
    const std::size_t fluid = ps.size() - ps.fluid_begin;
    if (first == 0) first = fluid;
    EXPECT_EQ(fluid, first) << "anchor " << anchor;
  }
}

}  // namespace
}  // namespace mpsdem
