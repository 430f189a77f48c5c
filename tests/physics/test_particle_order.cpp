// Sorting the fluid by neighbour cell (numerics.sort_interval) is a matter of memory order only:
// the flow is the same, particle by particle (matched by id), up to the PPE's tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "support/run_case.hpp"

namespace mpsdem {
namespace {

TEST(ParticleOrder, SortingByCellLeavesTheFlowUnchanged) {
  const double l0 = 0.0146;
  auto run = [&](const char* interval) {
    auto sim = testing::load_simulation<2>("dam_break_2d", {"numerics.spacing=0.0146",
                                                            std::string("numerics.sort_interval=") + interval});
    for (int k = 0; k < 150; ++k) sim.advance(sim.next_dt());
    return sim;
  };
  const auto unsorted = run("0");
  const auto sorted = run("7");
  const auto& a = unsorted.particles();
  const auto& b = sorted.particles();
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(unsorted.time(), sorted.time());
  // Unsorted, particle i has id i; sorted, the fluid is a permutation of it and the solids stay.
  std::vector<std::uint32_t> ids(b.id);
  std::sort(ids.begin(), ids.end());
  std::vector<std::uint32_t> all(a.size());
  std::iota(all.begin(), all.end(), 0u);
  ASSERT_EQ(ids, all);
  std::size_t moved = 0;
  double worst_x = 0.0, worst_p = 0.0, p_scale = 0.0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    const std::size_t i = b.id[k];
    ASSERT_EQ(a.id[i], i);
    if (k < b.fluid_begin) {
      ASSERT_EQ(i, k) << "a solid particle moved in memory";
    }
    moved += i != k;
    worst_x = std::max(worst_x, (b.x[k] - a.x[i]).norm());
    worst_p = std::max(worst_p, std::abs(b.p[k] - a.p[i]));
    p_scale = std::max(p_scale, a.p[i]);
  }
  EXPECT_GT(moved, b.fluid_count() / 2);  // the sort did reorder
  // A particle matched to the wrong one would be some l0 away: the match holds to 1e-6 l0.
  EXPECT_LT(worst_x, 1e-6 * l0);
  EXPECT_LT(worst_p, 1e-5 * p_scale);
  std::printf("largest difference, sorted against unsorted: position %.3g l0, pressure %.3g of the largest\n",
              worst_x / l0, worst_p / p_scale);
}

}  // namespace
}  // namespace mpsdem
