#pragma once
// The state of a run and one coupled MPS-DEM step, read top to bottom (paper, Fig. 1):
//   1. the fluid step (mps/), with the bodies' particles where the last step left them;
//   2. the fluid's loads on each body: pressure (eq. 14-15) and viscous shear;
//   3. n = dt / dt_dem DEM sub-steps: contact forces recomputed (eq. 9-10, summed as eq. 12-13),
//      fluid loads and gravity held, each body integrated (eq. 11);
//   4. the bodies' particles placed at the new pose.
#include <string>
#include <vector>

#include "mpsdem/bodies/rigid_body.hpp"
#include "mpsdem/core/phase_timer.hpp"
#include "mpsdem/mps/fluid_step.hpp"
#include "mpsdem/neighbors/neighbor_list.hpp"
#include "mpsdem/setup/scene.hpp"

namespace mpsdem {

class BinaryWriter;
class BinaryReader;

struct StepReport {
  double dt = 0.0;
  int dem_substeps = 0;
  FluidStepStats fluid;
};

template <int D>
class Simulation {
 public:
  explicit Simulation(Scene<D> scene);

  // The step to take next: the fixed dt, or the CFL/viscous limit capped by dt_max, and never past
  // the end time by more than a rounding error.
  double next_dt() const;
  StepReport advance(double dt);

  // Throws SimulationFault on NaN/inf, a fluid particle outside the domain box, or a body passing
  // through a wall (DEM overlap beyond dem.overlap_limit).
  void check_state() const;
  // With numerics.remove_escaped_fluid: removes the fluid particles outside the domain box (they
  // left through an open side) and returns how many; otherwise 0. Call before check_state.
  std::size_t remove_escaped_fluid();
  std::size_t removed_fluid() const { return removed_fluid_; }
  // Fluid particles the wall guard has put back onto a solid's surface, over the run (mps/wall_guard.hpp).
  std::size_t wall_corrections() const { return wall_corrections_; }
  // The same by solid: [0] the fixed walls, [1 + b] body b.
  const std::vector<std::uint64_t>& wall_corrections_by_solid() const { return wall_corrections_by_solid_; }

  double time() const { return time_; }
  std::size_t step_count() const { return step_; }
  bool finished() const;
  const ParticleSet<D>& particles() const { return scene_.particles; }
  ParticleSet<D>& particles() { return scene_.particles; }
  const CaseSpec<D>& spec() const { return scene_.spec; }
  const Scene<D>& scene() const { return scene_; }
  PhaseTimer& timer() { return timer_; }
  const PhaseTimer& timer() const { return timer_; }
  const NeighborSearch<D>& neighbors() const { return search_; }
  double n0() const { return fluid_.parameters().n0(); }
  const Vec<D>& domain_min() const { return domain_lo_; }
  bool outside_domain(const Vec<D>& x) const {
    return (x.array() < domain_lo_.array()).any() || (x.array() > domain_hi_.array()).any();
  }
  const Vec<D>& domain_max() const { return domain_hi_; }

  const std::vector<RigidBody<D>>& bodies() const { return scene_.bodies; }
  // Loads of the last step (contact parts averaged over its DEM sub-steps).
  const std::vector<BodyLoads<D>>& body_loads() const { return loads_; }
  // Per body over the last step: most simultaneous contacts, deepest overlap [m].
  const std::vector<DemStats>& dem_stats() const { return dem_stats_; }
  // The complete dynamic state, for checkpoints: time, step, particles, bodies, DEM contact
  // histories, the coupling's relaxed loads and the neighbour list's build positions, so that a
  // run resumed from it continues bitwise as the uninterrupted run (simulation_state.cpp).
  void write_state(BinaryWriter& w) const;
  // Throws InputError when the state does not belong to this case (other particle or body counts).
  void read_state(BinaryReader& r);
  // Whether a checkpoint taken now resumes bitwise: at steps where the solver's setup is rebuilt.
  bool at_checkpoint_step() const { return step_ % static_cast<std::size_t>(scene_.spec.mps.amg_reuse) == 0; }

  // Start-up warnings (for example a DEM step too long for the contact stiffness).
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  void step_bodies(double dt);
  void sort_fluid_by_cell();
  void warn_about_gamma();
  static constexpr double kGammaAdvisory = 0.1;  // the weight of eq. 8's density term warned above

  Scene<D> scene_;
  FluidSolver<D> fluid_;
  NeighborSearch<D> search_;
  PhaseTimer timer_;
  double time_ = 0.0;
  std::size_t step_ = 0;
  Vec<D> domain_lo_, domain_hi_;
  std::vector<BodyLoads<D>> loads_;
  std::vector<Wrench<D>> relaxed_fluid_;  // the fluid loads the bodies move with (see step_bodies)
  std::vector<Vec<D>> motion_origin_;     // centre of mass at set-up: where a prescribed motion starts
  bool first_body_step_ = true;
  std::vector<DemStats> dem_stats_;
  std::vector<std::string> warnings_;
  std::size_t removed_fluid_ = 0;
  std::size_t wall_corrections_ = 0;
  std::vector<std::uint64_t> wall_corrections_by_solid_;
};

}  // namespace mpsdem
