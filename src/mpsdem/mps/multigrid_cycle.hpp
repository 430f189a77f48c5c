#pragma once
// One multigrid V-cycle over a stored hierarchy, threaded with OpenMP: the preconditioner of
// "amg-cg". The hierarchy (coarse operators, interpolations, smoother scalings) is built by
// BoomerAMG (hypre_solver.cpp copies it out); the cycle is ours because Debian's hypre is built
// without OpenMP, so its own cycle runs on one thread (docs/performance.md).
#include <Eigen/Core>
#include <Eigen/Dense>
#include <vector>

#include "mpsdem/mps/pressure_solver.hpp"

namespace mpsdem {

class MultigridCycle {
 public:
  // Level l < coarsest: its operator (none for l = 0: the finest is passed to apply, so that it
  // can change between setups), the interpolation from level l + 1, and the smoother's scaling.
  struct Level {
    CsrMatrix a;              // level >= 1
    CsrMatrix interpolation;  // P: n_l x n_{l+1}; the restriction is P^T (not stored)
    Eigen::VectorXd l1;       // l1-Jacobi: u += (f - A u) / l1, one sweep down and one up
  };

  MultigridCycle() = default;
  // levels: the finer levels (at least one); coarsest: the coarsest level's operator, solved
  // exactly (a dense Cholesky factor; it must be symmetric positive definite).
  MultigridCycle(std::vector<Level> levels, const CsrMatrix& coarsest);

  bool empty() const { return levels_.empty(); }
  Eigen::Index size() const { return levels_.empty() ? 0 : levels_.front().interpolation.rows(); }
  int num_levels() const { return static_cast<int>(levels_.size()) + 1; }

  // z = M^-1 r: one V-cycle from z = 0 with finest as level 0's operator (the same sparsity
  // pattern or not: only its size must match). Symmetric in r (Jacobi down and up, R = P^T, an
  // exact coarsest solve), so it preconditions CG.
  void apply(const CsrMatrix& finest, const Eigen::VectorXd& r, Eigen::VectorXd& z);

 private:
  std::vector<Level> levels_;
  Eigen::LLT<Eigen::MatrixXd> coarsest_;
  // Per level: right-hand side, solution, residual (work space, kept to avoid allocation).
  std::vector<Eigen::VectorXd> f_, u_, res_;
  std::vector<double> partial_;  // per-thread sums of the restriction
};

// Threaded sparse kernels of the cycle (also used by its tests).
// y = A x
void parallel_product(const CsrMatrix& a, const Eigen::VectorXd& x, Eigen::VectorXd& y);
// y = f - A x
void parallel_residual(const CsrMatrix& a, const Eigen::VectorXd& f, const Eigen::VectorXd& x,
                       Eigen::VectorXd& y);
// y = A^T x without A^T: each thread sums its static share of A's rows into its own part of
// partial (resized to threads x columns), the parts then added in thread order (reproducible).
void parallel_transpose_product(const CsrMatrix& a, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                                std::vector<double>& partial);

}  // namespace mpsdem
