#pragma once
// hypre BoomerAMG-preconditioned CG ("amg-cg"), built when hypre is found (MPSDEM_HAVE_HYPRE).
#include <memory>

#include "mpsdem/mps/pressure_solver.hpp"

namespace mpsdem {

// The AMG hierarchy is built on the first solve and then only after refresh_setup().
std::unique_ptr<PressureSolver> make_hypre_amg_cg(double tolerance, int max_iterations);

}  // namespace mpsdem
