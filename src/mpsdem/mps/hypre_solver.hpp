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
// the compact operator as the preconditioner: a hierarchy several times cheaper to build and to
// cycle through.
std::unique_ptr<PressureSolver> make_compact_amg_cg(double tolerance, int max_iterations);

}  // namespace mpsdem
