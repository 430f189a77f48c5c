#include "mpsdem/mps/multigrid_cycle.hpp"

#include <omp.h>

#include <algorithm>
#include <utility>

#include "mpsdem/core/error.hpp"
#include "mpsdem/core/parallel.hpp"

namespace mpsdem {

namespace {

// store(i, (A x)_i) for every row i, rows shared among the threads.
template <class Store>
void for_each_row_product(const CsrMatrix& a, const Eigen::VectorXd& x, Store&& store) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  parallel_for(a.rows(), [&](std::ptrdiff_t i) {
    double s = 0.0;
    for (int k = outer[i]; k < outer[i + 1]; ++k) s += value[k] * x[inner[k]];
    store(i, s);
  });
}

// y = A^T x with x_i = x_of(i), each computed once, by the thread that owns row i: each thread
// sums its static share of A's rows into its own part of partial, the parts then added in thread
// order (reproducible whatever the thread count's scheduling).
template <class XOf>
void transpose_product(const CsrMatrix& a, XOf&& x_of, Eigen::VectorXd& y, std::vector<double>& partial) {
  const std::ptrdiff_t rows = a.rows();
  const std::ptrdiff_t cols = a.cols();
  const int threads = rows > kParallelEntries ? omp_get_max_threads() : 1;
  const std::size_t need = static_cast<std::size_t>(threads) * static_cast<std::size_t>(cols);
  if (partial.size() < need) partial.resize(need);
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  int used = threads;
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int count = omp_get_num_threads();
    if (t == 0) used = count;
    double* mine = partial.data() + static_cast<std::ptrdiff_t>(t) * cols;
    std::fill(mine, mine + cols, 0.0);
    for (std::ptrdiff_t i = rows * t / count; i < rows * (t + 1) / count; ++i) {
      const double xi = x_of(i);
      for (int k = outer[i]; k < outer[i + 1]; ++k) mine[inner[k]] += value[k] * xi;
    }
  }
  y.resize(cols);
  parallel_for(cols, [&](std::ptrdiff_t j) {
    double s = 0.0;
    for (int t = 0; t < used; ++t) s += partial[static_cast<std::size_t>(t * cols + j)];
    y[j] = s;
  });
}

// (A x)_i for one row.
inline double row_product(const CsrMatrix& a, std::ptrdiff_t i, const Eigen::VectorXd& x) {
  const int* outer = a.outerIndexPtr();
  const int* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  double s = 0.0;
  for (int k = outer[i]; k < outer[i + 1]; ++k) s += value[k] * x[inner[k]];
  return s;
}

}  // namespace

void parallel_product(const CsrMatrix& a, const Eigen::VectorXd& x, Eigen::VectorXd& y) {
  y.resize(a.rows());
  for_each_row_product(a, x, [&](std::ptrdiff_t i, double s) { y[i] = s; });
}

void parallel_residual(const CsrMatrix& a, const Eigen::VectorXd& f, const Eigen::VectorXd& x,
                       Eigen::VectorXd& y) {
  y.resize(a.rows());
  for_each_row_product(a, x, [&](std::ptrdiff_t i, double s) { y[i] = f[i] - s; });
}

void parallel_transpose_product(const CsrMatrix& a, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                                std::vector<double>& partial) {
  transpose_product(a, [&](std::ptrdiff_t i) { return x[i]; }, y, partial);
}

MultigridCycle::MultigridCycle(std::vector<Level> levels, const CsrMatrix& coarsest)
    : levels_(std::move(levels)) {
  if (levels_.empty()) throw Error("multigrid cycle: no levels");
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    const Level& lv = levels_[l];
    const Eigen::Index n = lv.interpolation.rows();
    const Eigen::Index nc = lv.interpolation.cols();
    const Eigen::Index next = l + 1 < levels_.size() ? levels_[l + 1].interpolation.rows() : coarsest.rows();
    if (lv.l1.size() != n || nc != next ||
        (l > 0 && (lv.a.rows() != n || lv.a.cols() != n))) {
      throw Error("multigrid cycle: the sizes of level " + std::to_string(l) + " do not match");
    }
  }
  coarsest_.compute(Eigen::MatrixXd(coarsest));
  if (coarsest_.info() != Eigen::Success) {
    throw Error("multigrid cycle: the coarsest operator is not positive definite");
  }
  const std::size_t count = levels_.size() + 1;
  f_.resize(count);
  u_.resize(count);
  res_.resize(count);
}

void MultigridCycle::apply(const CsrMatrix& finest, const Eigen::VectorXd& r, Eigen::VectorXd& z) {
  const std::size_t coarse = levels_.size();
  if (finest.rows() != size() || r.size() != size()) throw Error("multigrid cycle: size mismatch");
  // Down: one Jacobi sweep from zero, u = f / l1 (kept for the up pass), then the residual f - A u
  // formed row by row as the restriction reads it (one pass over A, no residual vector).
  for (std::size_t l = 0; l < coarse; ++l) {
    const Level& lv = levels_[l];
    const CsrMatrix& a = l == 0 ? finest : lv.a;
    const Eigen::VectorXd& f = l == 0 ? r : f_[l];
    Eigen::VectorXd& u = u_[l];
    u.resize(a.rows());
    parallel_for(a.rows(), [&](std::ptrdiff_t i) { u[i] = f[i] / lv.l1[i]; });
    transpose_product(lv.interpolation, [&](std::ptrdiff_t i) { return f[i] - row_product(a, i, u); }, f_[l + 1],
                      partial_);
  }
  u_[coarse] = coarsest_.solve(f_[coarse]);
  // Up: the coarse correction interpolated, then one Jacobi sweep (into a second vector: Jacobi
  // reads the old u of the neighbours).
  for (std::size_t l = coarse; l-- > 0;) {
    const Level& lv = levels_[l];
    const CsrMatrix& a = l == 0 ? finest : lv.a;
    const Eigen::VectorXd& f = l == 0 ? r : f_[l];
    Eigen::VectorXd& u = u_[l];
    for_each_row_product(lv.interpolation, u_[l + 1], [&](std::ptrdiff_t i, double s) { u[i] += s; });
    Eigen::VectorXd& out = l == 0 ? z : res_[l];
    out.resize(a.rows());
    parallel_for(a.rows(), [&](std::ptrdiff_t i) { out[i] = u[i] + (f[i] - row_product(a, i, u)) / lv.l1[i]; });
    if (l > 0) std::swap(u, out);
  }
}

}  // namespace mpsdem
