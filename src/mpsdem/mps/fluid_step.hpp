#pragma once
// One semi-implicit MPS step (paper, "MPS formulation"): explicit viscosity and gravity, particle
// prediction, pressure Poisson equation (eq. 8), pressure-gradient correction (eq. 4).
// Solid particles are read only: their positions and velocities are set by their owners.
#include <memory>
#include <vector>

#include "mpsdem/core/phase_timer.hpp"
#include "mpsdem/mps/parameters.hpp"
#include "mpsdem/mps/pressure_equation.hpp"
#include "mpsdem/mps/pressure_solver.hpp"
#include "mpsdem/neighbors/neighbor_list.hpp"

namespace mpsdem {

struct FluidStepStats {
  SolveStats solve;
  std::size_t unknowns = 0;
  std::size_t surface_particles = 0;
  std::size_t film_particles = 0;
  std::size_t wall_corrections = 0;  // fluid particles put back onto a wall surface (wall_guard)
  std::vector<std::size_t> wall_corrections_by_solid;  // the same by solid: [0] fixed walls, [1 + b] body b
  bool neighbor_rebuild = false;
};

template <int D>
class FluidSolver {
 public:
  explicit FluidSolver(const MpsParameters<D>& params);

  // Advances the fluid particles by dt. Throws SimulationFault when the PPE does not converge.
  FluidStepStats step(ParticleSet<D>& ps, NeighborSearch<D>& search, double dt, PhaseTimer& timer);

  // Number density and free-surface flags at the current positions (for output and start-up).
  void update_density_and_surface(ParticleSet<D>& ps, const NeighborList& nl) const;

  const MpsParameters<D>& parameters() const { return params_; }
  // The next solve rebuilds the solver's setup (the AMG hierarchy), see Simulation::advance.
  void refresh_solver_setup() { solver_->refresh_setup(); }
  // The last step's pressure system (which particles carried a pressure in the gradient).
  const PressureSystem<D>& pressure_system() const { return system_; }

 private:
  MpsParameters<D> params_;
  std::unique_ptr<PressureSolver> solver_;
  PressureSystem<D> system_;
  std::vector<Vec<D>> u_star_;  // holds lap u until u* is formed
  std::vector<Vec<D>> grad_p_;  // also the matrix-free PPE product's scratch during the solve
  std::vector<double> div_;
  std::vector<Vec<D>> solid_x_;  // the solids' positions at the start of the step (restored at its end)
};

}  // namespace mpsdem
