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
  virtual SolveStats solve(const CsrMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
  virtual std::string name() const = 0;
};

// Names: "cg-jacobi" (CG, diagonal preconditioner), "cg-ic" (CG, incomplete Cholesky), "amg-cg"
// (CG, hypre BoomerAMG; when built with hypre). amg_reuse: rebuild the AMG hierarchy every so many
// solves.
std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance,
                                                     int max_iterations, int amg_reuse = 1);
std::vector<std::string> pressure_solver_names();

}  // namespace mpsdem
