#pragma once
// The linear solver behind the pressure Poisson equation, selectable by name.
#include <Eigen/SparseCore>
#include <memory>
#include <string>
#include <vector>

namespace mpsdem {

using CsrMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

struct SolveStats {
  int iterations = 0;
  double residual = 0.0;  // relative: |b - Ax| / |b|
  bool converged = false;
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  // Solves A x = b for symmetric positive definite A; x holds the initial guess on entry.
  // compact: a sparser SPD matrix close to A in spectrum (same size, same identity rows), on which
  // a solver may build its preconditioner; required when uses_compact_operator(), else ignored.
  virtual SolveStats solve(const CsrMatrix& a, const CsrMatrix* compact, const Eigen::VectorXd& b,
                           Eigen::VectorXd& x) = 0;
  virtual bool uses_compact_operator() const { return false; }
  virtual std::string name() const = 0;
  // Solvers with an expensive setup (AMG) reuse it across solves until this is called.
  virtual void refresh_setup() {}
};

// Names: "cg-jacobi" (CG, diagonal preconditioner), "cg-ic" (CG, incomplete Cholesky) and, when
// built with hypre, "amg-cg" (CG on A, one BoomerAMG V-cycle built on the compact operator as the
// preconditioner) and "amg-cg-full" (hypre's CG, BoomerAMG built on A itself); the AMG hierarchies
// are rebuilt on refresh_setup().
std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance,
                                                     int max_iterations);
std::vector<std::string> pressure_solver_names();
// "amg-cg" in a build with hypre, else "cg-jacobi".
std::string default_pressure_solver();

}  // namespace mpsdem
