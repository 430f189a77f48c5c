#include <algorithm>
#include <cmath>
#include <limits>

#include "mpsdem/core/error.hpp"
#include "mpsdem/neighbors/neighbor_list.hpp"

namespace mpsdem {

template <int D>
NeighborSearch<D>::NeighborSearch(double cutoff, double skin, double near_cutoff)
    : cutoff_(cutoff), skin_(skin), near_cutoff_(near_cutoff < cutoff ? near_cutoff : 0.0) {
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
  const double h = radius();
  Vec<D> lo = Vec<D>::Constant(std::numeric_limits<double>::max());
  Vec<D> hi = Vec<D>::Constant(std::numeric_limits<double>::lowest());
  for (const auto& xi : x) {
    lo = lo.cwiseMin(xi);
    hi = hi.cwiseMax(xi);
  }
  IVec<D> dims;
  std::size_t cells = 1;
  for (int d = 0; d < D; ++d) {
    const double extent = n ? hi[d] - lo[d] : 0.0;
    if (!std::isfinite(extent)) throw Error("NeighborSearch: non-finite particle position");
    dims[d] = std::max(1, static_cast<int>(std::floor(extent / h)) + 1);
    cells *= static_cast<std::size_t>(dims[d]);
  }
  if (cells > 8 * n + 1024 && cells > (std::size_t{1} << 28)) {
    throw Error("NeighborSearch: particles spread over a domain too large for the cell grid");
  }
  auto cell_coord = [&](const Vec<D>& p) {
    IVec<D> c;
    for (int d = 0; d < D; ++d) {
      c[d] = std::min(dims[d] - 1, static_cast<int>((p[d] - lo[d]) / h));
    }
    return c;
  };
  auto linear = [&](const IVec<D>& c) {
    std::size_t k = 0;
    for (int d = D - 1; d >= 0; --d) k = k * static_cast<std::size_t>(dims[d]) + c[d];
    return k;
  };

  // Counting sort of particles by cell.
  cell_of_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) cell_of_[i] = static_cast<std::uint32_t>(linear(cell_coord(x[i])));
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  }

  // Two passes over the 3^D neighbouring cells: count, then fill, so the CSR is exact and the
  // result does not depend on the thread count.
  const double h2 = h * h;
  auto visit = [&](std::size_t i, auto&& emit) {
    const IVec<D> c = cell_coord(x[i]);
    IVec<D> lo_c, hi_c;
    for (int d = 0; d < D; ++d) {
      lo_c[d] = std::max(0, c[d] - 1);
      hi_c[d] = std::min(dims[d] - 1, c[d] + 1);
    }
    IVec<D> k = lo_c;
    while (true) {
      const std::size_t cell = linear(k);
      for (std::uint32_t s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
        const std::uint32_t j = sorted_[s];
        if (j != i && (x[j] - x[i]).squaredNorm() < h2) emit(j);
      }
      int d = 0;
      while (d < D && ++k[d] > hi_c[d]) {
        k[d] = lo_c[d];
        ++d;
      }
      if (d == D) break;
    }
  };
  list_.offsets.assign(n + 1, 0);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t count = 0;
    visit(i, [&](std::uint32_t) { ++count; });
    list_.offsets[i + 1] = count;
  }
  for (std::size_t i = 0; i < n; ++i) list_.offsets[i + 1] += list_.offsets[i];
  list_.index.resize(list_.offsets[n]);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t k = list_.offsets[i];
    visit(i, [&](std::uint32_t j) { list_.index[k++] = j; });
    std::sort(list_.index.begin() + static_cast<std::ptrdiff_t>(list_.offsets[i]),
              list_.index.begin() + static_cast<std::ptrdiff_t>(list_.offsets[i + 1]));
  }
  if (near_cutoff_ > 0.0) {
    // The near list: the same pairs filtered by the shorter radius (same order).
    const double r2 = (near_cutoff_ + skin_) * (near_cutoff_ + skin_);
    near_.offsets.assign(n + 1, 0);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t c = 0;
      for (std::uint32_t j : list_.of(i)) c += (x[j] - x[i]).squaredNorm() < r2;
      near_.offsets[i + 1] = c;
    }
    for (std::size_t i = 0; i < n; ++i) near_.offsets[i + 1] += near_.offsets[i];
    near_.index.resize(near_.offsets[n]);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t k = near_.offsets[i];
      for (std::uint32_t j : list_.of(i)) {
        if ((x[j] - x[i]).squaredNorm() < r2) near_.index[k++] = j;
      }
    }
  }
  x_at_build_ = x;
  ++builds_;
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
