#include "mpsdem/mps/pressure_solver.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>

#include "mpsdem/core/error.hpp"
#include "mpsdem/mps/hypre_solver.hpp"

namespace mpsdem {

namespace {

template <class Preconditioner>
class EigenCg final : public PressureSolver {
 public:
  EigenCg(std::string name, double tolerance, int max_iterations) : name_(std::move(name)) {
    cg_.setTolerance(tolerance);
    cg_.setMaxIterations(max_iterations);
  }
  SolveStats solve(const PressureOperatorView& op, const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    SolveStats s;
    if (op.size == 0) {
      s.converged = true;
      return s;
    }
    if (!op.matrix) throw Error(name_ + ": the system matrix was not assembled");
    cg_.compute(*op.matrix);
    if (cg_.info() != Eigen::Success) {
      s.converged = false;
      s.residual = std::numeric_limits<double>::infinity();
      return s;
    }
    x = cg_.solveWithGuess(b, x);
    s.iterations = static_cast<int>(cg_.iterations());
    s.residual = cg_.error();
    s.converged = cg_.info() == Eigen::Success;
    return s;
  }
  std::string name() const override { return name_; }

 private:
  std::string name_;
  // Lower|Upper on a row-major matrix lets Eigen run the product on several threads.
  Eigen::ConjugateGradient<CsrMatrix, Eigen::Lower | Eigen::Upper, Preconditioner> cg_;
};

}  // namespace

std::string default_pressure_solver() {
#ifdef MPSDEM_HAVE_HYPRE
  return "amg-cg";  // the fastest on the 20k dam break (docs/performance.md)
#else
  return "cg-jacobi";
#endif
}

std::vector<std::string> pressure_solver_names() {
#ifdef MPSDEM_HAVE_HYPRE
  return {"cg-jacobi", "cg-ic", "amg-cg", "amg-cg-full"};
#else
  return {"cg-jacobi", "cg-ic"};
#endif
}

std::unique_ptr<PressureSolver> make_pressure_solver(const std::string& name, double tolerance,
                                                     int max_iterations) {
#ifdef MPSDEM_HAVE_HYPRE
  if (name == "amg-cg") return make_compact_amg_cg(tolerance, max_iterations);
  if (name == "amg-cg-full") return make_hypre_amg_cg(tolerance, max_iterations);
#endif
  if (name == "cg-ic") {
    return std::make_unique<EigenCg<Eigen::IncompleteCholesky<double, Eigen::Lower, Eigen::AMDOrdering<int>>>>(
        name, tolerance, max_iterations);
  }
  if (name == "cg-jacobi") {
    return std::make_unique<EigenCg<Eigen::DiagonalPreconditioner<double>>>(name, tolerance,
                                                                          max_iterations);
  }
  throw Error("unknown pressure solver '" + name + "'");
}

}  // namespace mpsdem
