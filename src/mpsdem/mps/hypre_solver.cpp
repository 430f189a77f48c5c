// Conjugate gradient preconditioned with algebraic multigrid (hypre BoomerAMG), on one process.
#include "mpsdem/mps/hypre_solver.hpp"

#ifdef MPSDEM_HAVE_HYPRE
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <mpi.h>

#include <cstdlib>
#include <vector>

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
    // Matrix (IJ -> ParCSR), rebuilt every solve: the unknowns change from step to step.
    HYPRE_IJMatrix ij;
    HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, n - 1, &ij);
    HYPRE_IJMatrixSetObjectType(ij, HYPRE_PARCSR);
    std::vector<HYPRE_Int> sizes(n), rows(n);
    for (HYPRE_Int r = 0; r < n; ++r) {
      rows[r] = r;
      sizes[r] = a.outerIndexPtr()[r + 1] - a.outerIndexPtr()[r];
    }
    HYPRE_IJMatrixSetRowSizes(ij, sizes.data());
    HYPRE_IJMatrixInitialize(ij);
    std::vector<HYPRE_BigInt> cols(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros());
    std::vector<HYPRE_BigInt> big_rows(rows.begin(), rows.end());
    HYPRE_IJMatrixSetValues(ij, n, sizes.data(), big_rows.data(), cols.data(), a.valuePtr());
    HYPRE_IJMatrixAssemble(ij);
    HYPRE_ParCSRMatrix par_a;
    HYPRE_IJMatrixGetObject(ij, reinterpret_cast<void**>(&par_a));

    auto make_vector = [&](const double* values, HYPRE_IJVector& v, HYPRE_ParVector& pv) {
      HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, &v);
      HYPRE_IJVectorSetObjectType(v, HYPRE_PARCSR);
      HYPRE_IJVectorInitialize(v);
      HYPRE_IJVectorSetValues(v, n, big_rows.data(), values);
      HYPRE_IJVectorAssemble(v);
      HYPRE_IJVectorGetObject(v, reinterpret_cast<void**>(&pv));
    };
    HYPRE_IJVector ib, ix;
    HYPRE_ParVector pb, px;
    make_vector(b.data(), ib, pb);
    make_vector(x.data(), ix, px);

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
    HYPRE_ParCSRPCGSetup(pcg, par_a, pb, px);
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
    HYPRE_IJVectorSetValues(ix, n, big_rows.data(), x.data());  // restart from the guess
    }
    HYPRE_IJVectorGetValues(ix, n, big_rows.data(), x.data());
    HYPRE_IJVectorDestroy(ib);
    HYPRE_IJVectorDestroy(ix);
    HYPRE_IJMatrixDestroy(ij);  // the reused hierarchy keeps its own copies of the coarse levels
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
