#include <algorithm>
#include <cmath>
#include <limits>

#include "mpsdem/core/error.hpp"
#include "mpsdem/neighbors/neighbor_list.hpp"

namespace mpsdem {

template <int D>
NeighborSearch<D>::NeighborSearch(double cutoff, double skin, double list_cutoff)
    : cutoff_(cutoff), skin_(skin), list_cutoff_(list_cutoff > 0.0 && list_cutoff < cutoff ? list_cutoff : cutoff) {
  if (!(cutoff > 0.0) || !(skin >= 0.0)) throw Error("NeighborSearch: cutoff must be > 0, skin >= 0");
}

template <int D>
bool NeighborSearch<D>::update(const std::vector<Vec<D>>& x, bool force) {
  bool rebuild = force || x.size() != x_at_build_.size();
  if (!rebuild) {
    const double limit2 = 0.25 * skin_ * skin_;
    const std::size_t n = x.size();
    int moved = 0;
#pragma omp parallel for reduction(|| : moved) schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if ((x[i] - x_at_build_[i]).squaredNorm() > limit2) moved = 1;
    }
    rebuild = moved != 0;
  }
  if (rebuild) build(x);
  return rebuild;
}

template <int D>
void NeighborSearch<D>::build(const std::vector<Vec<D>>& x) {
  const std::size_t n = x.size();
  if (n > std::numeric_limits<std::uint32_t>::max()) throw Error("NeighborSearch: too many particles");
  const double h = cell_size();
  Vec<D> lo = Vec<D>::Constant(std::numeric_limits<double>::max());
  Vec<D> hi = Vec<D>::Constant(std::numeric_limits<double>::lowest());
  for (const auto& xi : x) {
    lo = lo.cwiseMin(xi);
    hi = hi.cwiseMax(xi);
  }
  std::size_t cells = 1;
  for (int d = 0; d < D; ++d) {
    const double extent = n ? hi[d] - lo[d] : 0.0;
    if (!std::isfinite(extent)) throw Error("NeighborSearch: non-finite particle position");
    dims_[d] = std::max(1, static_cast<int>(std::floor(extent / h)) + 1);
    cells *= static_cast<std::size_t>(dims_[d]);
  }
  if (cells > 8 * n + 1024 && cells > (std::size_t{1} << 28)) {
    throw Error("NeighborSearch: particles spread over a domain too large for the cell grid");
  }
  lo_ = n ? lo : Vec<D>::Zero();
  x_at_build_ = x;

  // Counting sort of particles by cell (ascending index within a cell).
  std::vector<std::uint32_t> cell_of(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) cell_of[i] = static_cast<std::uint32_t>(linear(cell_coord(x[i])));
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of[i] + 1];
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }
  list_ = collect(Within(*this, x_at_build_, list_cutoff_ + skin_, 0.0), n);  // at the build positions
  ++builds_;
}

template <int D>
NeighborList NeighborSearch<D>::list_within(const std::vector<Vec<D>>& x, double radius) const {
  return collect(within(x, radius), x.size());
}

template <int D>
NeighborList NeighborSearch<D>::collect(const Within& near, std::size_t n) const {
  // Two passes over the cells: count, then fill, so the CSR is exact and the result does not
  // depend on the thread count; each row sorted by index.
  NeighborList out;
  out.offsets.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t count = 0;
    near.visit(i, [&](std::uint32_t) { ++count; });
    out.offsets[i + 1] = count;
  }
  for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
  out.index.resize(out.offsets[n]);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t k = out.offsets[i];
    near.visit(i, [&](std::uint32_t j) { out.index[k++] = j; });
    std::sort(out.index.begin() + static_cast<std::ptrdiff_t>(out.offsets[i]),
              out.index.begin() + static_cast<std::ptrdiff_t>(out.offsets[i + 1]));
  }
  return out;
}

template <int D>
NeighborList brute_force_neighbors(const std::vector<Vec<D>>& x, double radius) {
  NeighborList out;
  out.offsets.push_back(0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = 0; j < x.size(); ++j) {
      if (j != i && (x[j] - x[i]).norm() < radius) out.index.push_back(static_cast<std::uint32_t>(j));
    }
    out.offsets.push_back(out.index.size());
  }
  return out;
}

template class NeighborSearch<2>;
template class NeighborSearch<3>;
template NeighborList brute_force_neighbors<2>(const std::vector<Vec<2>>&, double);
template NeighborList brute_force_neighbors<3>(const std::vector<Vec<3>>&, double);

}  // namespace mpsdem
