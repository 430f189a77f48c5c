#pragma once
// hypre BoomerAMG-preconditioned CG ("amg-cg"), built when hypre is found (MPSDEM_HAVE_HYPRE).
#include <memory>

#include "mpsdem/mps/pressure_solver.hpp"

namespace mpsdem {

// reuse: rebuild the AMG hierarchy every `reuse` solves (1: every solve).
std::unique_ptr<PressureSolver> make_hypre_amg_cg(double tolerance, int max_iterations, int reuse);

}  // namespace mpsdem
