// The cell-list neighbour search must match a brute-force search exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "mpsdem/neighbors/neighbor_list.hpp"

namespace mpsdem {
namespace {

template <int D>
void compare_with_brute_force(std::size_t count, double radius, double skin) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec<D>> x(count);
  for (auto& p : x)
    for (int d = 0; d < D; ++d) p[d] = u(rng) * (d == 0 ? 1.0 : 0.6);
  NeighborSearch<D> s(radius, skin);
  s.update(x, true);
  const NeighborList ref = brute_force_neighbors(x, radius + skin);
  ASSERT_EQ(s.list().offsets, ref.offsets);
  ASSERT_EQ(s.list().index, ref.index);
}

TEST(NeighborSearch, MatchesBruteForce2D) { compare_with_brute_force<2>(3000, 0.04, 0.0); }
TEST(NeighborSearch, MatchesBruteForce3D) { compare_with_brute_force<3>(3000, 0.1, 0.02); }

// The pairs out to the cutoff that are not stored (NeighborSearch::within), after the particles
// moved less than skin/2 since the build: exactly the brute-force pairs at the new positions.
template <int D>
void compare_within_with_brute_force(std::size_t count, double cutoff, double list_cutoff, double skin) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec<D>> x(count);
  for (auto& p : x)
    for (int d = 0; d < D; ++d) p[d] = u(rng) * (d == 0 ? 1.0 : 0.6);
  NeighborSearch<D> s(cutoff, skin, list_cutoff);
  s.update(x, true);
  ASSERT_EQ(s.list().index, brute_force_neighbors(x, list_cutoff + skin).index);
  for (auto& p : x) {
    Vec<D> step;
    for (int d = 0; d < D; ++d) step[d] = u(rng) - 0.5;
    p += 0.45 * skin * step.normalized();  // under skin/2: the cells stay valid
  }
  ASSERT_FALSE(s.update(x));
  // The cutoff, and radii under it (whose visits skip the cells out of reach), the list's included.
  for (const double radius : {cutoff, 0.7 * cutoff, list_cutoff, 0.3 * cutoff}) {
    const NeighborList ref = brute_force_neighbors(x, radius);
    const auto within = s.within(x, radius);
    for (std::size_t i = 0; i < count; ++i) {
      std::vector<std::uint32_t> got;
      within.visit(i, [&](std::uint32_t j) { got.push_back(j); });
      std::sort(got.begin(), got.end());
      const auto want = ref.of(i);
      ASSERT_EQ(got, std::vector<std::uint32_t>(want.begin(), want.end())) << "particle " << i << ", radius " << radius;
    }
    const NeighborList listed = s.list_within(x, radius);
    ASSERT_EQ(listed.offsets, ref.offsets) << "radius " << radius;
    ASSERT_EQ(listed.index, ref.index) << "radius " << radius;
  }
}

TEST(NeighborSearch, UnstoredPairsMatchBruteForce2D) { compare_within_with_brute_force<2>(3000, 0.08, 0.04, 0.01); }
TEST(NeighborSearch, UnstoredPairsMatchBruteForce3D) { compare_within_with_brute_force<3>(3000, 0.12, 0.06, 0.02); }

TEST(NeighborSearch, RebuildsOnlyAfterHalfSkin) {
  std::vector<Vec<2>> x = {{0.0, 0.0}, {0.05, 0.0}, {0.5, 0.5}};
  NeighborSearch<2> s(0.06, 0.02);
  EXPECT_TRUE(s.update(x));
  x[0].x() += 0.009;  // under skin/2
  EXPECT_FALSE(s.update(x));
  x[0].x() += 0.002;  // over skin/2 in all
  EXPECT_TRUE(s.update(x));
  EXPECT_EQ(s.builds(), 2u);
}

}  // namespace
}  // namespace mpsdem
