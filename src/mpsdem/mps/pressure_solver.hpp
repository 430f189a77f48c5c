#pragma once
// The linear solver behind the pressure Poisson equation, selectable by name.
#include <Eigen/SparseCore>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mpsdem {

using CsrMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;

struct SolveStats {
  int iterations = 0;
  double residual = 0.0;  // relative: |b - Ax| / |b|
  bool converged = false;
  double setup_seconds = 0.0;  // of the solve's wall time, building the preconditioner (AMG setup)
};

// The symmetric positive definite A of a solve: as a matrix when it was assembled, always as a
// product, and a sparser SPD matrix close to A in spectrum (same size, same decoupled rows) on
// which a solver may build its preconditioner.
struct PressureOperatorView {
  const CsrMatrix* matrix = nullptr;                                     // A, or nullptr
  std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)> apply;  // y = A x
  const CsrMatrix* compact = nullptr;                                    // or nullptr
  // Fills the matrix an AMG preconditioner is built on, on the compact pattern
  // (assemble_sparsified_operator); when empty, the compact operator is used.
  std::function<void(CsrMatrix&)> sparsified;
  Eigen::Index size = 0;
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  // Solves A x = b; x holds the initial guess on entry. a.matrix is set when needs_matrix(),
  // a.compact when uses_compact_operator().
  virtual SolveStats solve(const PressureOperatorView& a, const Eigen::VectorXd& b, Eigen::VectorXd& x) = 0;
  virtual bool needs_matrix() const { return true; }
  virtual bool uses_compact_operator() const { return false; }
  virtual std::string name() const = 0;
  // Solvers with an expensive setup (AMG) reuse it across solves until this is called.
  virtual void refresh_setup() {}
};

// Names: "cg-jacobi" (CG, diagonal preconditioner), "cg-ic" (CG, incomplete Cholesky) and, when
// built with hypre, "amg-cg" (CG on A, one BoomerAMG V-cycle built on A sparsified onto the
// compact pattern as the preconditioner) and "amg-cg-full" (hypre's CG, BoomerAMG built on A itself); the AMG hierarchies
// are rebuilt on refresh_setup().
std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance,
                                                     int max_iterations);
std::vector<std::string> pressure_solver_names();
// "amg-cg" in a build with hypre, else "cg-jacobi".
std::string default_pressure_solver();

}  // namespace mpsdem
