#pragma once
// Cell-linked neighbour search with a Verlet skin, and the compact (CSR) list of the short-range
// pairs it stores: every pair closer than list_cutoff + skin, valid until some particle has moved
// skin/2; longer-range pairs are visited through the cells.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "mpsdem/core/error.hpp"
#include "mpsdem/core/vec.hpp"

namespace mpsdem {

struct NeighborList {
  std::vector<std::size_t> offsets;   // size N+1; neighbours of i are index[offsets[i] .. offsets[i+1])
  std::vector<std::uint32_t> index;   // neighbour indices (never i itself)

  std::size_t particle_count() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::span<const std::uint32_t> of(std::size_t i) const {
    return {index.data() + offsets[i], offsets[i + 1] - offsets[i]};
  }
  // f(j) for every listed neighbour j of i (the interface NeighborSearch::Within shares).
  template <class F>
  void visit(std::size_t i, F&& f) const {
    for (std::uint32_t j : of(i)) f(j);
  }
};

template <int D>
class NeighborSearch {
 public:
  // cutoff: the largest interaction radius (of `within`); skin: extra margin that lets the cells
  // and the list be reused; list_cutoff (optional, <= cutoff): the radius of the stored list, the
  // short-range operators' (cutoff when not given). Pairs out to cutoff are not stored but
  // visited through the cells (`within`): a list at the Laplacian's 4 l0 would hold some 55
  // neighbours (220 B) per particle in 2D, for the viscous term alone.
  NeighborSearch(double cutoff, double skin, double list_cutoff = 0.0);

  // Rebuilds the cells and the list when particles were added/removed or any moved more than
  // skin/2 since the last build. Returns true when it rebuilt.
  bool update(const std::vector<Vec<D>>& x, bool force = false);

  // Pairs within list_cutoff + skin, each row in ascending index order.
  const NeighborList& list() const { return list_; }
  double cutoff() const { return cutoff_; }
  double radius() const { return cutoff_ + skin_; }
  std::size_t builds() const { return builds_; }

  // The neighbours of i within `radius` (<= cutoff) at positions x, which must be those the
  // particles have now (each within skin/2 of the last build, as update() ensures), visited
  // through the cells of the last build in cell order.
  class Within {
   public:
    // margin: how far the particles may have moved since the last build, together (skin; 0 at
    // the build positions).
    Within(const NeighborSearch& s, const std::vector<Vec<D>>& x, double radius, double margin)
        : s_(s), x_(x), r2_(radius * radius), reach_(radius + margin) {}
    // In two passes: the cells' candidates inside the radius are gathered first, each written
    // and kept by advancing the count (no branch: in a disordered arrangement whether a
    // candidate lies inside is a coin toss the CPU mispredicts), then f runs over them. The
    // gathered indices are one buffer per thread: f must not call visit itself.
    template <class F>
    void visit(std::size_t i, F&& f) const {
      thread_local std::vector<std::uint32_t> kept;
      std::size_t m = 0;
      const Vec<D>& xi = x_[i];
      s_.visit_cell_runs(i, reach_, [&](const std::uint32_t* first, const std::uint32_t* last) {
        const std::size_t need = m + static_cast<std::size_t>(last - first);
        if (kept.size() < need) kept.resize(2 * need);
        for (const std::uint32_t* p = first; p != last; ++p) {
          const std::uint32_t j = *p;
          kept[m] = j;
          m += static_cast<std::size_t>((j != i) & ((x_[j] - xi).squaredNorm() < r2_));
        }
      });
      for (std::size_t k = 0; k < m; ++k) f(kept[k]);
    }

   private:
    const NeighborSearch& s_;
    const std::vector<Vec<D>>& x_;
    double r2_;
    double reach_;
  };
  Within within(const std::vector<Vec<D>>& x, double radius) const {
    if (radius > cutoff_ * (1.0 + 1e-12) || x.size() != x_at_build_.size()) {
      throw Error("NeighborSearch::within: radius beyond the cutoff, or positions of other particles");
    }
    return Within(*this, x, radius, skin_);
  }
  // The pairs within `radius` as a stored list (for the rare users that need one).
  NeighborList list_within(const std::vector<Vec<D>>& x, double radius) const;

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
  NeighborList collect(const Within& near, std::size_t n) const;
  IVec<D> cell_coord(const Vec<D>& p) const {
    IVec<D> c;
    for (int d = 0; d < D; ++d) c[d] = std::min(dims_[d] - 1, static_cast<int>((p[d] - lo_[d]) / cell_size()));
    return c;
  }
  std::size_t linear(const IVec<D>& c) const {
    std::size_t k = 0;
    for (int d = D - 1; d >= 0; --d) k = k * static_cast<std::size_t>(dims_[d]) + c[d];
    return k;
  }
  // Cells of half the search radius, visited at most 2 deep: 5^D cells of (r/2)^D hold fewer
  // particles than 3^D cells of r^D (in 2D 110 against 160 candidates per particle, in 3D 560
  // against 970).
  double cell_size() const { return 0.5 * radius(); }
  // Every particle (i included) in the cells at the last build that the box of
  // half-width `reach` (<= radius()) around i's position then overlaps: a shorter radius than the
  // cutoff (the stored list's) visits 3^D or 4^D cells, not 5^D. (Cutting each row to the ball
  // as well costs more in square roots than it saves at the Laplacian's radius.)
  // The particles come as runs f(first, last) of indices: a row of cells along x is one run.
  template <class F>
  void visit_cell_runs(std::size_t i, double reach, F&& f) const {
    const Vec<D>& xb = x_at_build_[i];
    const double h = cell_size();
    reach += 1e-9 * h;  // cell bounds in floating point: never cut a particle off by rounding
    IVec<D> lo_c, hi_c;
    for (int d = 0; d < D; ++d) {
      lo_c[d] = std::max(0, static_cast<int>(std::floor((xb[d] - reach - lo_[d]) / h)));
      hi_c[d] = std::min(dims_[d] - 1, static_cast<int>((xb[d] + reach - lo_[d]) / h));
    }
    // The cells of one row along x are consecutive in the cell order: one run of particles each.
    IVec<D> k = lo_c;
    const std::size_t row_cells = static_cast<std::size_t>(hi_c[0] - lo_c[0]) + 1;
    while (true) {
      const std::size_t first = linear(k);
      f(sorted_.data() + cell_start_[first], sorted_.data() + cell_start_[first + row_cells]);
      int d = 1;
      while (d < D && ++k[d] > hi_c[d]) {
        k[d] = lo_c[d];
        ++d;
      }
      if (d >= D) break;
    }
  }

  double cutoff_;
  double skin_;
  double list_cutoff_;
  NeighborList list_;
  std::vector<Vec<D>> x_at_build_;
  Vec<D> lo_ = Vec<D>::Zero();
  IVec<D> dims_ = IVec<D>::Ones();
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> sorted_;
  std::size_t builds_ = 0;
};

// Reference O(N^2) search, for tests: every j != i with |x_j - x_i| < radius, ascending j.
template <int D>
NeighborList brute_force_neighbors(const std::vector<Vec<D>>& x, double radius);

}  // namespace mpsdem
