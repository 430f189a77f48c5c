// Conjugate gradient preconditioned with algebraic multigrid (hypre BoomerAMG), on one process.
#include "mpsdem/mps/hypre_solver.hpp"

#ifdef MPSDEM_HAVE_HYPRE
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include <algorithm>
#include <cstdlib>

#include "mpsdem/core/error.hpp"
#include "mpsdem/mps/conjugate_gradient.hpp"

namespace mpsdem {

namespace {

// hypre needs MPI; a single process uses MPI_COMM_SELF. Initialised once, finalised at exit.
void ensure_mpi() {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (initialised) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  std::atexit([] {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (!finalised) MPI_Finalize();
  });
}

HYPRE_Int skip_setup(HYPRE_Solver, HYPRE_ParCSRMatrix, HYPRE_ParVector, HYPRE_ParVector) { return 0; }

// Our CSR matrix (square, one process) as a hypre ParCSR matrix: all of it in the "diag" block,
// with the diagonal entry first in each row, as hypre's smoothers expect.
hypre_ParCSRMatrix* make_matrix(const CsrMatrix& a) {
  const HYPRE_Int n = static_cast<HYPRE_Int>(a.rows());
  const HYPRE_Int nnz = static_cast<HYPRE_Int>(a.nonZeros());
  HYPRE_BigInt starts[2] = {0, n};
  hypre_ParCSRMatrix* m = hypre_ParCSRMatrixCreate(MPI_COMM_SELF, n, n, starts, starts, 0, nnz, 0);
  hypre_ParCSRMatrixInitialize(m);
  hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(m);
  std::copy(a.outerIndexPtr(), a.outerIndexPtr() + n + 1, hypre_CSRMatrixI(diag));
  std::copy(a.innerIndexPtr(), a.innerIndexPtr() + nnz, hypre_CSRMatrixJ(diag));
  std::copy(a.valuePtr(), a.valuePtr() + nnz, hypre_CSRMatrixData(diag));
  hypre_CSRMatrixReorder(diag);
  hypre_CSRMatrixSetRownnz(diag);
  hypre_ParCSRMatrixSetNumNonzeros(m);
  return m;
}

// A view of the compact matrix, whose rows already hold the diagonal first
// (assemble_compact_operator): hypre reads our arrays in place, no copy (about 160 B per particle
// at 13 non-zeros per row).
hypre_ParCSRMatrix* make_matrix_view(const CsrMatrix& a) {
  static_assert(sizeof(HYPRE_Int) == sizeof(int) && sizeof(HYPRE_Real) == sizeof(double));
  const HYPRE_Int n = static_cast<HYPRE_Int>(a.rows());
  const HYPRE_Int nnz = static_cast<HYPRE_Int>(a.nonZeros());
  for (HYPRE_Int i = 0; i < n; ++i) {
    const HYPRE_Int first = a.outerIndexPtr()[i];
    if (first == a.outerIndexPtr()[i + 1] || a.innerIndexPtr()[first] != i) {
      throw Error("amg-cg: the compact operator's rows must start with their diagonal");
    }
  }
  HYPRE_BigInt starts[2] = {0, n};
  // Created empty, so that hypre allocates only the row offsets (its destructor frees those
  // whoever owns the data); the columns and values are ours, not freed by hypre.
  hypre_ParCSRMatrix* m = hypre_ParCSRMatrixCreate(MPI_COMM_SELF, n, n, starts, starts, 0, 0, 0);
  hypre_ParCSRMatrixInitialize(m);
  hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(m);
  std::copy(a.outerIndexPtr(), a.outerIndexPtr() + n + 1, hypre_CSRMatrixI(diag));
  hypre_CSRMatrixOwnsData(diag) = 0;
  hypre_CSRMatrixJ(diag) = const_cast<HYPRE_Int*>(a.innerIndexPtr());
  hypre_CSRMatrixData(diag) = const_cast<HYPRE_Real*>(a.valuePtr());
  hypre_CSRMatrixNumNonzeros(diag) = nnz;
  hypre_CSRMatrixSetRownnz(diag);
  hypre_ParCSRMatrixSetNumNonzeros(m);
  return m;
}

hypre_ParVector* make_vector(HYPRE_Int n, const double* values) {
  HYPRE_BigInt starts[2] = {0, n};
  hypre_ParVector* v = hypre_ParVectorCreate(MPI_COMM_SELF, n, starts);
  hypre_ParVectorInitialize(v);
  std::copy(values, values + n, hypre_VectorData(hypre_ParVectorLocalVector(v)));
  return v;
}

// The BoomerAMG settings of both solvers (docs/performance.md has the comparisons behind them).
HYPRE_Solver create_amg() {
  HYPRE_Solver amg = nullptr;
  HYPRE_BoomerAMGCreate(&amg);
  HYPRE_BoomerAMGSetCoarsenType(amg, 10);  // HMIS
  HYPRE_BoomerAMGSetInterpType(amg, 6);    // extended+i
  HYPRE_BoomerAMGSetPMaxElmts(amg, 4);
  HYPRE_BoomerAMGSetAggNumLevels(amg, 1);
  HYPRE_BoomerAMGSetStrongThreshold(amg, 0.25);
  HYPRE_BoomerAMGSetRelaxType(amg, 18);    // l1-scaled Jacobi (cheapest per cycle here)
  HYPRE_BoomerAMGSetNumSweeps(amg, 1);
  HYPRE_BoomerAMGSetMaxIter(amg, 1);       // one V-cycle per application: a fixed linear operator
  HYPRE_BoomerAMGSetTol(amg, 0.0);
  HYPRE_BoomerAMGSetPrintLevel(amg, 0);
  return amg;
}

// The hierarchy and when to rebuild it: when asked (refresh_setup: every numerics.amg_reuse
// steps, on a schedule of the step number so that a resumed run rebuilds where the original did)
// or when the size changes; reused as a preconditioner in between. A solve that fails with a
// reused hierarchy is repeated with a fresh one.
class AmgHierarchy {
 public:
  AmgHierarchy() { ensure_mpi(); }
  ~AmgHierarchy() { release(); }
  AmgHierarchy(const AmgHierarchy&) = delete;
  AmgHierarchy& operator=(const AmgHierarchy&) = delete;
  // Whether the next solve of size n must build a fresh hierarchy; clears the request.
  bool take_rebuild(HYPRE_Int n) {
    const bool rebuild = !amg_ || refresh_ || n != last_n_;
    refresh_ = false;
    return rebuild;
  }
  HYPRE_Solver fresh(HYPRE_Int n) {
    release();
    amg_ = create_amg();
    last_n_ = n;
    return amg_;
  }
  HYPRE_Solver get() const { return amg_; }
  void request_refresh() { refresh_ = true; }

 private:
  void release() {
    if (amg_) HYPRE_BoomerAMGDestroy(amg_);
    amg_ = nullptr;
  }
  HYPRE_Solver amg_ = nullptr;
  bool refresh_ = true;
  HYPRE_Int last_n_ = -1;
};

bool converged(double residual, double tolerance) { return residual <= tolerance * 1.0001; }

// What both AMG solvers share: the stopping rule and the reused hierarchy.
class AmgSolver : public PressureSolver {
 public:
  AmgSolver(double tolerance, int max_iterations) : tolerance_(tolerance), max_iterations_(max_iterations) {}
  void refresh_setup() override { amg_.request_refresh(); }

 protected:
  double tolerance_;
  int max_iterations_;
  AmgHierarchy amg_;
};

class HypreAmgCg final : public AmgSolver {
 public:
  using AmgSolver::AmgSolver;

  SolveStats solve(const PressureOperatorView& op, const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    SolveStats s;
    const HYPRE_Int n = static_cast<HYPRE_Int>(op.size);
    if (n == 0) {
      s.converged = true;
      return s;
    }
    if (!op.matrix) throw Error("amg-cg-full: the system matrix was not assembled");
    const CsrMatrix& a = *op.matrix;
    if (b.norm() == 0.0) {
      x.setZero();
      s.converged = true;
      return s;
    }
    // The matrix, rebuilt every solve (the unknowns change from step to step), written straight
    // into hypre's ParCSR (no IJ interface: one copy less, in time and memory).
    hypre_ParCSRMatrix* par_a = make_matrix(a);
    hypre_ParVector* pb = make_vector(n, b.data());
    hypre_ParVector* px = make_vector(n, x.data());
    double* px_data = hypre_VectorData(hypre_ParVectorLocalVector(px));
    bool rebuild = amg_.take_rebuild(n);
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (rebuild) amg_.fresh(n);
      HYPRE_Solver pcg;
      HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &pcg);
      HYPRE_PCGSetTol(pcg, tolerance_);
      HYPRE_PCGSetMaxIter(pcg, max_iterations_);
      HYPRE_PCGSetTwoNorm(pcg, 1);
      HYPRE_PCGSetPrintLevel(pcg, 0);
      HYPRE_PCGSetPrecond(pcg, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                          rebuild ? reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSetup)
                                  : reinterpret_cast<HYPRE_PtrToSolverFcn>(skip_setup),
                          amg_.get());
      HYPRE_ParCSRPCGSetup(pcg, par_a, pb, px);  // HYPRE_ParCSRMatrix is hypre_ParCSRMatrix*, likewise the vectors
      const HYPRE_Int err = HYPRE_ParCSRPCGSolve(pcg, par_a, pb, px);
      HYPRE_Int its = 0;
      HYPRE_Real rel = 0.0;
      HYPRE_PCGGetNumIterations(pcg, &its);
      HYPRE_PCGGetFinalRelativeResidualNorm(pcg, &rel);
      HYPRE_ClearAllErrors();
      HYPRE_ParCSRPCGDestroy(pcg);
      s.iterations += static_cast<int>(its);
      s.residual = rel;
      s.converged = (err == 0 || (err & HYPRE_ERROR_CONV) == 0) && converged(rel, tolerance_) && its > 0;
      if (s.converged || rebuild) break;
      rebuild = true;
      std::copy(x.data(), x.data() + n, px_data);  // restart from the guess
    }
    std::copy(px_data, px_data + n, x.data());
    hypre_ParVectorDestroy(pb);
    hypre_ParVectorDestroy(px);
    hypre_ParCSRMatrixDestroy(par_a);  // a solve resets the hierarchy's finest level to its own A
    return s;
  }
  std::string name() const override { return "amg-cg-full"; }
};

// CG of our own on A (its product threaded, A possibly matrix-free), preconditioned by one
// BoomerAMG V-cycle on the compact matrix P: the hierarchy's coarse levels come from the P of its
// setup step, its finest level is the current P.
class CompactAmgCg final : public AmgSolver {
 public:
  using AmgSolver::AmgSolver;

  SolveStats solve(const PressureOperatorView& op, const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    const HYPRE_Int n = static_cast<HYPRE_Int>(op.size);
    if (n == 0) return SolveStats{0, 0.0, true};
    SolveStats s;
    if (!op.compact || op.compact->rows() != op.size) throw Error("amg-cg: no compact operator of the system's size");
    hypre_ParCSRMatrix* par_p = make_matrix_view(*op.compact);
    hypre_ParVector* hr = make_vector(n, b.data());
    hypre_ParVector* hz = make_vector(n, b.data());
    double* hr_data = hypre_VectorData(hypre_ParVectorLocalVector(hr));
    double* hz_data = hypre_VectorData(hypre_ParVectorLocalVector(hz));
    auto vcycle = [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) {
      std::copy(r.data(), r.data() + n, hr_data);
      std::fill(hz_data, hz_data + n, 0.0);
      HYPRE_BoomerAMGSolve(amg_.get(), par_p, hr, hz);
      std::copy(hz_data, hz_data + n, z.data());
    };
    bool rebuild = amg_.take_rebuild(n);
    const Eigen::VectorXd guess = x;
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (rebuild) HYPRE_BoomerAMGSetup(amg_.fresh(n), par_p, hr, hz);
      x = guess;
      const SolveStats one = preconditioned_cg(op.apply, vcycle, b, x, tolerance_, max_iterations_);
      s.iterations += one.iterations;
      s.residual = one.residual;
      s.converged = one.converged;
      if (s.converged || rebuild) break;
      rebuild = true;
    }
    hypre_ParVectorDestroy(hr);
    hypre_ParVectorDestroy(hz);
    hypre_ParCSRMatrixDestroy(par_p);
    return s;
  }
  bool needs_matrix() const override { return false; }
  bool uses_compact_operator() const override { return true; }
  std::string name() const override { return "amg-cg"; }
};

}  // namespace

std::unique_ptr<PressureSolver> make_hypre_amg_cg(double tolerance, int max_iterations) {
  return std::make_unique<HypreAmgCg>(tolerance, max_iterations);
}

std::unique_ptr<PressureSolver> make_compact_amg_cg(double tolerance, int max_iterations) {
  return std::make_unique<CompactAmgCg>(tolerance, max_iterations);
}

}  // namespace mpsdem
#endif
