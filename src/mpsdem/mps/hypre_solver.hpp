#pragma once
// hypre BoomerAMG-preconditioned CG ("amg-cg", "amg-cg-full"), built when hypre is found
// (MPSDEM_HAVE_HYPRE).
#include <memory>

#include "mpsdem/mps/pressure_solver.hpp"

namespace mpsdem {

// In both, the AMG hierarchy is built on the first solve and then only after refresh_setup().
// "amg-cg-full": hypre's CG on A, BoomerAMG built on A.
std::unique_ptr<PressureSolver> make_hypre_amg_cg(double tolerance, int max_iterations);
// "amg-cg": CG on A (threaded products; A may be matrix-free), one BoomerAMG V-cycle built on
// A sparsified onto the compact pattern (or the compact operator) as the preconditioner: a
// hierarchy several times cheaper to build and to cycle through.
std::unique_ptr<PressureSolver> make_compact_amg_cg(double tolerance, int max_iterations);

// For the tests: one V-cycle z = M^-1 r by hypre and by our threaded copy of its hierarchy, for
// the hierarchy "amg-cg" sets up on p (symmetric positive definite, each row's diagonal first);
// returns max |z_ours - z_hypre| / max |z_hypre|, or -1 when the hierarchy was not copied.
double boomeramg_cycle_difference(const CsrMatrix& p, const Eigen::VectorXd& r);

}  // namespace mpsdem
