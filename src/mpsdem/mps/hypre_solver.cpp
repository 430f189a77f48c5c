// Conjugate gradient preconditioned with algebraic multigrid (hypre BoomerAMG), on one process.
#include "mpsdem/mps/hypre_solver.hpp"

#ifdef MPSDEM_HAVE_HYPRE
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <memory>

#include "mpsdem/core/error.hpp"
#include "mpsdem/mps/conjugate_gradient.hpp"
#include "mpsdem/mps/multigrid_cycle.hpp"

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
  // extended+e through matrix-matrix products: the same CG iterations as extended+i (6) on the
  // Heinrich slide and the dam break (10.6 / 11.7 against 10.6 / 11.6 per step), in half its
  // setup time (docs/performance.md, 2026-12-18, sixth session).
  HYPRE_BoomerAMGSetInterpType(amg, 18);
  HYPRE_BoomerAMGSetPMaxElmts(amg, 3);     // 11.3 CG iterations per step on the 20k dam break (4: 12.2), a smaller hierarchy
  HYPRE_BoomerAMGSetAggNumLevels(amg, 0);  // no aggressive coarsening: 11-12 CG iterations, not 21 (a bigger hierarchy)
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
    const bool rebuild = !built_ || refresh_ || n != last_n_;
    refresh_ = false;
    return rebuild;
  }
  HYPRE_Solver fresh(HYPRE_Int n) {
    release();
    amg_ = create_amg();
    built_ = true;
    last_n_ = n;
    return amg_;
  }
  HYPRE_Solver get() const { return amg_; }
  void request_refresh() { refresh_ = true; }
  // Frees hypre's copy of the hierarchy once it has been copied out; it still counts as built.
  void discard() { release(); }

 private:
  void release() {
    if (amg_) HYPRE_BoomerAMGDestroy(amg_);
    amg_ = nullptr;
  }
  HYPRE_Solver amg_ = nullptr;
  bool built_ = false;
  bool refresh_ = true;
  HYPRE_Int last_n_ = -1;
};

bool converged(double residual, double tolerance) { return residual <= tolerance * 1.0001; }

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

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
      const auto setup_start = std::chrono::steady_clock::now();
      HYPRE_ParCSRPCGSetup(pcg, par_a, pb, px);  // HYPRE_ParCSRMatrix is hypre_ParCSRMatrix*, likewise the vectors
      if (rebuild) s.setup_seconds += seconds_since(setup_start);  // else skip_setup: nothing built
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

// hypre's CSR block as our matrix (a copy).
CsrMatrix copy_csr(hypre_CSRMatrix* m) {
  const Eigen::Index rows = hypre_CSRMatrixNumRows(m);
  const Eigen::Index cols = hypre_CSRMatrixNumCols(m);
  const HYPRE_Int* offsets = hypre_CSRMatrixI(m);
  return CsrMatrix(Eigen::Map<const CsrMatrix>(rows, cols, offsets[rows], offsets, hypre_CSRMatrixJ(m),
                                               hypre_CSRMatrixData(m)));
}

// The hierarchy of a BoomerAMG setup (create_amg's settings) as our threaded cycle, which repeats
// hypre's V-cycle for those settings: l1-Jacobi with weight 1 in natural order, one sweep down and
// one up, R = P^T, the coarsest level solved exactly (tests/unit/test_multigrid_cycle.cpp compares
// the two). Empty (use hypre's cycle) when the hierarchy is a single level or the settings differ.
// release: free hypre's copy of each level once it is copied (the peak memory then holds hypre's
// hierarchy and one level, not two hierarchies); hypre's cycle is not usable afterwards.
MultigridCycle copy_hierarchy(HYPRE_Solver solver, bool release) {
  auto* data = reinterpret_cast<hypre_ParAMGData*>(solver);
  const int count = hypre_ParAMGDataNumLevels(data);
  hypre_ParCSRMatrix** a = hypre_ParAMGDataAArray(data);
  hypre_ParCSRMatrix** p = hypre_ParAMGDataPArray(data);
  hypre_Vector** l1 = hypre_ParAMGDataL1Norms(data);
  const HYPRE_Int* relax = hypre_ParAMGDataGridRelaxType(data);
  if (count < 2 || !l1 || hypre_ParAMGDataRelaxOrder(data) != 0 || relax[1] != 18 || relax[2] != 18 ||
      hypre_ParAMGDataRestriction(data) != 0 || hypre_ParAMGDataCycleType(data) != 1) {
    return {};
  }
  for (int l = 0; l + 1 < count; ++l) {
    if (!l1[l] || hypre_ParAMGDataRelaxWeight(data)[l] != 1.0 ||
        hypre_CSRMatrixNumCols(hypre_ParCSRMatrixOffd(p[l])) != 0) {
      return {};
    }
  }
  std::vector<MultigridCycle::Level> levels(count - 1);
  for (int l = 0; l + 1 < count; ++l) {
    MultigridCycle::Level& lv = levels[l];
    if (l > 0) lv.a = copy_csr(hypre_ParCSRMatrixDiag(a[l]));
    lv.interpolation = copy_csr(hypre_ParCSRMatrixDiag(p[l]));
    lv.l1 = Eigen::Map<const Eigen::VectorXd>(hypre_VectorData(l1[l]), lv.interpolation.rows());
    if (release) {  // hypre's destructor skips the null entries
      if (l > 0) {
        hypre_ParCSRMatrixDestroy(a[l]);
        a[l] = nullptr;
      }
      hypre_ParCSRMatrixDestroy(p[l]);
      p[l] = nullptr;
      hypre_SeqVectorDestroy(l1[l]);
      l1[l] = nullptr;
    }
  }
  return MultigridCycle(std::move(levels), copy_csr(hypre_ParCSRMatrixDiag(a[count - 1])));
}

// hypre's view of the compact matrix and two work vectors, for a setup or hypre's own cycle.
struct HypreOperands {
  HypreOperands(const CsrMatrix& compact, const Eigen::VectorXd& b)
      : n(static_cast<HYPRE_Int>(b.size())), matrix(make_matrix_view(compact)), r(make_vector(n, b.data())),
        z(make_vector(n, b.data())) {}
  ~HypreOperands() {
    hypre_ParVectorDestroy(r);
    hypre_ParVectorDestroy(z);
    hypre_ParCSRMatrixDestroy(matrix);
  }
  HypreOperands(const HypreOperands&) = delete;
  HypreOperands& operator=(const HypreOperands&) = delete;
  double* r_data() { return hypre_VectorData(hypre_ParVectorLocalVector(r)); }
  double* z_data() { return hypre_VectorData(hypre_ParVectorLocalVector(z)); }
  HYPRE_Int n;
  hypre_ParCSRMatrix* matrix;
  hypre_ParVector* r;
  hypre_ParVector* z;
};

// CG of our own on A (its product threaded, A possibly matrix-free), preconditioned by one V-cycle
// over a hierarchy BoomerAMG sets up on a sparse matrix P close to A: A sparsified onto the compact
// pattern (op.sparsified), or the compact operator itself. P and its hierarchy are those of the
// setup step, kept until the next setup; the cycle is our threaded copy of hypre's (hypre's own
// when the copy is not possible).
class CompactAmgCg final : public AmgSolver {
 public:
  using AmgSolver::AmgSolver;

  SolveStats solve(const PressureOperatorView& op, const Eigen::VectorXd& b, Eigen::VectorXd& x) override {
    const HYPRE_Int n = static_cast<HYPRE_Int>(op.size);
    if (n == 0) return SolveStats{0, 0.0, true};
    SolveStats s;
    if (!op.compact || op.compact->rows() != op.size) throw Error("amg-cg: no compact operator of the system's size");
    std::unique_ptr<HypreOperands> hypre;
    auto hypre_cycle = [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) {
      std::copy(r.data(), r.data() + n, hypre->r_data());
      std::fill(hypre->z_data(), hypre->z_data() + n, 0.0);
      HYPRE_BoomerAMGSolve(amg_.get(), hypre->matrix, hypre->r, hypre->z);
      std::copy(hypre->z_data(), hypre->z_data() + n, z.data());
    };
    // The finest level: the sparsified A of the last setup, kept until the next one, or the
    // current compact operator (no copy: the least memory).
    const CsrMatrix& finest = op.sparsified ? finest_ : *op.compact;
    auto our_cycle = [&](const Eigen::VectorXd& r, Eigen::VectorXd& z) { cycle_.apply(finest, r, z); };
    bool rebuild = amg_.take_rebuild(n);
    const Eigen::VectorXd guess = x;
    for (int attempt = 0; attempt < 2; ++attempt) {
      if (rebuild) {
        const auto setup_start = std::chrono::steady_clock::now();
        cycle_ = MultigridCycle();  // the last hierarchy's memory free for the new one
        if (op.sparsified) op.sparsified(finest_);
        hypre = std::make_unique<HypreOperands>(finest, b);
        HYPRE_BoomerAMGSetup(amg_.fresh(n), hypre->matrix, hypre->r, hypre->z);
        cycle_ = copy_hierarchy(amg_.get(), true);
        if (!cycle_.empty()) amg_.discard();  // our copy is all the solves need
        s.setup_seconds += seconds_since(setup_start);
      }
      if (cycle_.empty() && !hypre) hypre = std::make_unique<HypreOperands>(finest, b);
      x = guess;
      const SolveStats one = cycle_.empty() ? preconditioned_cg(op.apply, hypre_cycle, b, x, tolerance_, max_iterations_)
                                            : preconditioned_cg(op.apply, our_cycle, b, x, tolerance_, max_iterations_);
      s.iterations += one.iterations;
      s.residual = one.residual;
      s.converged = one.converged;
      if (s.converged || rebuild) break;
      rebuild = true;
    }
    return s;
  }
  bool needs_matrix() const override { return false; }
  bool uses_compact_operator() const override { return true; }
  std::string name() const override { return "amg-cg"; }

 private:
  MultigridCycle cycle_;
  // With op.sparsified: the matrix of the last setup, the cycle's finest level until the next
  // setup, as its coarse levels are.
  CsrMatrix finest_;
};

}  // namespace

double boomeramg_cycle_difference(const CsrMatrix& p, const Eigen::VectorXd& r) {
  ensure_mpi();
  HypreOperands h(p, r);
  HYPRE_Solver amg = create_amg();
  HYPRE_BoomerAMGSetup(amg, h.matrix, h.r, h.z);
  MultigridCycle ours = copy_hierarchy(amg, false);
  double difference = -1.0;
  if (!ours.empty()) {
    std::fill(h.z_data(), h.z_data() + h.n, 0.0);
    HYPRE_BoomerAMGSolve(amg, h.matrix, h.r, h.z);
    const Eigen::Map<const Eigen::VectorXd> theirs(h.z_data(), h.n);
    Eigen::VectorXd z;
    ours.apply(p, r, z);
    difference = (z - theirs).cwiseAbs().maxCoeff() / theirs.cwiseAbs().maxCoeff();
  }
  HYPRE_BoomerAMGDestroy(amg);
  return difference;
}

std::unique_ptr<PressureSolver> make_hypre_amg_cg(double tolerance, int max_iterations) {
  return std::make_unique<HypreAmgCg>(tolerance, max_iterations);
}

std::unique_ptr<PressureSolver> make_compact_amg_cg(double tolerance, int max_iterations) {
  return std::make_unique<CompactAmgCg>(tolerance, max_iterations);
}

}  // namespace mpsdem
#endif
