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

hypre_ParVector* make_vector(HYPRE_Int n, const double* values) {
  HYPRE_BigInt starts[2] = {0, n};
  hypre_ParVector* v = hypre_ParVectorCreate(MPI_COMM_SELF, n, starts);
  hypre_ParVectorInitialize(v);
  std::copy(values, values + n, hypre_VectorData(hypre_ParVectorLocalVector(v)));
  return v;
}

class HypreAmgCg final : public PressureSolver {
 public:
  HypreAmgCg(double tolerance, int max_iterations) : tolerance_(tolerance), max_iterations_(max_iterations) {
    ensure_mpi();
  }
  ~HypreAmgCg() override { release(); }

  SolveStats solve(const CsrMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    SolveStats s;
    const HYPRE_Int n = static_cast<HYPRE_Int>(a.rows());
    if (n == 0) {
      s.converged = true;
      return s;
    }
    const double bnorm = b.norm();
    if (bnorm == 0.0) {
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

    // The AMG hierarchy is rebuilt when asked (refresh_setup: every numerics.amg_reuse steps, on
    // a schedule of the step number so that a resumed run rebuilds where the original did) and
    // reused as a preconditioner between;
    // a solve that fails with a reused hierarchy is repeated with a fresh one.
    bool rebuild = !amg_ || refresh_ || n != last_n_;
    refresh_ = false;
    for (int attempt = 0; attempt < 2; ++attempt) {
    if (rebuild) {
      release();
      HYPRE_BoomerAMGCreate(&amg_);
      HYPRE_BoomerAMGSetCoarsenType(amg_, 10);       // HMIS
      HYPRE_BoomerAMGSetInterpType(amg_, 6);         // extended+i
      HYPRE_BoomerAMGSetPMaxElmts(amg_, 4);
      HYPRE_BoomerAMGSetAggNumLevels(amg_, 1);
      HYPRE_BoomerAMGSetStrongThreshold(amg_, 0.25);
      HYPRE_BoomerAMGSetRelaxType(amg_, 18);         // l1-scaled Jacobi (cheapest per cycle here)
      HYPRE_BoomerAMGSetNumSweeps(amg_, 1);
      HYPRE_BoomerAMGSetMaxIter(amg_, 1);
      HYPRE_BoomerAMGSetTol(amg_, 0.0);
      HYPRE_BoomerAMGSetPrintLevel(amg_, 0);
      last_n_ = n;
    }
    HYPRE_Solver pcg;
    HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &pcg);
    HYPRE_PCGSetTol(pcg, tolerance_);
    HYPRE_PCGSetMaxIter(pcg, max_iterations_);
    HYPRE_PCGSetTwoNorm(pcg, 1);
    HYPRE_PCGSetPrintLevel(pcg, 0);
    HYPRE_PCGSetPrecond(pcg, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                        rebuild ? reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSetup)
                                : reinterpret_cast<HYPRE_PtrToSolverFcn>(skip_setup),
                        amg_);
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
    s.converged = (err == 0 || (err & HYPRE_ERROR_CONV) == 0) && rel <= tolerance_ * 1.0001 && its > 0;
    if (s.converged || rebuild) break;
    rebuild = true;
    std::copy(x.data(), x.data() + n, px_data);  // restart from the guess
    }
    std::copy(px_data, px_data + n, x.data());
    hypre_ParVectorDestroy(pb);
    hypre_ParVectorDestroy(px);
    hypre_ParCSRMatrixDestroy(par_a);  // the reused hierarchy keeps its own copies of the coarse levels
    return s;
  }
  std::string name() const override { return "amg-cg"; }
  void refresh_setup() override { refresh_ = true; }

 private:
  void release() {
    if (amg_) HYPRE_BoomerAMGDestroy(amg_);
    amg_ = nullptr;
  }
  double tolerance_;
  int max_iterations_;
  HYPRE_Solver amg_ = nullptr;
  bool refresh_ = true;
  HYPRE_Int last_n_ = -1;
};

}  // namespace

std::unique_ptr<PressureSolver> make_hypre_amg_cg(double tolerance, int max_iterations) {
  return std::make_unique<HypreAmgCg>(tolerance, max_iterations);
}

}  // namespace mpsdem
#endif
