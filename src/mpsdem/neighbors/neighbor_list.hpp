#pragma once
// Compact (CSR) neighbour list built from a cell-linked list, with a Verlet skin: it holds every
// pair closer than cutoff + skin, so it stays valid until some particle has moved skin/2.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mpsdem/core/vec.hpp"

namespace mpsdem {

struct NeighborList {
  std::vector<std::size_t> offsets;   // size N+1; neighbours of i are index[offsets[i] .. offsets[i+1])
  std::vector<std::uint32_t> index;   // neighbour indices (never i itself)

  std::size_t particle_count() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::span<const std::uint32_t> of(std::size_t i) const {
    return {index.data() + offsets[i], offsets[i + 1] - offsets[i]};
  }
};

template <int D>
class NeighborSearch {
 public:
  // cutoff: the largest interaction radius; skin: extra margin that lets the list be reused;
  // near_cutoff (optional, <= cutoff): a second, shorter list for the short-range operators.
  NeighborSearch(double cutoff, double skin, double near_cutoff = 0.0);

  // Rebuilds the list when particles were added/removed or any moved more than skin/2 since the
  // last build. Returns true when it rebuilt.
  bool update(const std::vector<Vec<D>>& x, bool force = false);

  const NeighborList& list() const { return list_; }
  // Pairs within near_cutoff + skin (the full list when no near cutoff was given).
  const NeighborList& near_list() const { return near_cutoff_ > 0.0 ? near_ : list_; }
  double cutoff() const { return cutoff_; }
  double radius() const { return cutoff_ + skin_; }
  std::size_t builds() const { return builds_; }

  // For checkpoints: the positions of the last build, and a rebuild at such positions (the list
  // is a function of them alone, so a resumed run gets the very list the interrupted one had).
  const std::vector<Vec<D>>& positions_at_build() const { return x_at_build_; }
  void rebuild_at(const std::vector<Vec<D>>& x_at_build, std::size_t builds) {
    build(x_at_build);
    builds_ = builds;
  }

  // Cell-sorted order of all particles from the last build (used to reorder for locality).
  const std::vector<std::uint32_t>& cell_order() const { return sorted_; }

 private:
  void build(const std::vector<Vec<D>>& x);

  double cutoff_;
  double skin_;
  double near_cutoff_;
  NeighborList list_;
  NeighborList near_;
  std::vector<Vec<D>> x_at_build_;
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> sorted_;
  std::size_t builds_ = 0;
};

// Reference O(N^2) search, for tests: every j != i with |x_j - x_i| < radius, ascending j.
template <int D>
NeighborList brute_force_neighbors(const std::vector<Vec<D>>& x, double radius);

}  // namespace mpsdem
