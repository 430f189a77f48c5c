#include "mpsdem/mps/fluid_step.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "mpsdem/core/error.hpp"
#include "mpsdem/mps/contact_film.hpp"
#include "mpsdem/mps/free_surface.hpp"
#include "mpsdem/mps/wall_guard.hpp"

namespace mpsdem {

template <int D>
FluidSolver<D>::FluidSolver(const MpsParameters<D>& params)
    : params_(params),
      solver_(make_pressure_solver(params.pressure_solver, params.solver_tolerance,
                                   params.solver_max_iterations)) {}

template <int D>
void FluidSolver<D>::update_density_and_surface(ParticleSet<D>& ps, const NeighborList& nl) const {
  // nl: pairs within at least re_density (the near list).
  const Range all{0, ps.size()};
  number_density(ps, nl, params_.w_density, all, kAllKinds, ps.n);
  const SurfaceRule rule{params_.n0(), params_.density_constants.f0, params_.surface_density,
                         params_.surface_check, params_.surface_asymmetry};
  detect_free_surface(ps, nl, params_.w_density, rule, all, ps.surface);
}

template <int D>
FluidStepStats FluidSolver<D>::step(ParticleSet<D>& ps, NeighborSearch<D>& search, double dt,
                                    PhaseTimer& timer) {
  FluidStepStats stats;
  const std::size_t n = ps.size();
  const std::size_t fb = ps.fluid_begin;
  const auto& lc = params_.laplacian_constants;
  u_star_.resize(n);
  grad_p_.resize(n);
  div_.resize(n);
  solid_x_.resize(fb);

  // 1. Explicit part: u* = u + dt (nu lap u + g), r* = r + dt u*  (solids keep their velocity,
  //    which is how a moving wall enters the viscous term and the divergence of eq. 8). The solids
  //    are carried to r + dt v as well, for the rest of the step: n* of eq. 8's density term is
  //    the arrangement at the step's end, and a moving wall left where it was reads as a density
  //    error of order |v| dt / l0 beside it, a pressure of order gamma rho |v| l0 / dt that pulls
  //    the body along and grows with the step (docs/theory.md, "Moving walls in n*").
  {
    auto t = timer.scope(Phase::Neighbors);
    stats.neighbor_rebuild = search.update(ps.x);
  }
  {
    auto t = timer.scope(Phase::Explicit);
    laplacian(ps, search.within(ps.x, params_.w_laplacian.re), params_.w_laplacian, lc.n0, lc.lambda,
              Range{fb, n}, kAllKinds, ps.v, u_star_);  // lap u, for the moment
    const double nu = params_.viscosity;
    const Vec<D> g = params_.gravity;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      if (i < fb) {
        u_star_[i] = ps.v[i];
        solid_x_[i] = ps.x[i];
        ps.x[i] += dt * ps.v[i];
        continue;
      }
      u_star_[i] = ps.v[i] + dt * (nu * u_star_[i] + g);
      ps.x[i] += dt * u_star_[i];
    }
  }
  {
    auto t = timer.scope(Phase::Neighbors);
    stats.neighbor_rebuild = search.update(ps.x) || stats.neighbor_rebuild;
  }
  const auto& near = search.list();  // within re_density

  // 2. Number density n* and free surface at the predicted positions.
  {
    auto t = timer.scope(Phase::DensitySurface);
    update_density_and_surface(ps, near);
    if (params_.contact_film) {
      stats.film_particles =
          apply_contact_film(ps, search.within(ps.x, params_.film_radius()), params_.film_radius(),
                             params_.density, params_.gravity, 0.5 * params_.spacing).film;
    }
    if (params_.surface_pressure_hydrostatic) {
      prescribe_surface_pressure(ps, near, params_.w_density, params_.density, params_.gravity,
                                 0.5 * params_.spacing);
    }
  }

  // 3. PPE with the mixed source of eq. 8, warm-started from the last solution (before clamping).
  {
    auto t = timer.scope(Phase::PpeAssembly);
    system_divergence(ps, near, params_, u_star_, system_, div_);
    // The paper's operator (eq. 6 at re_laplacian) needs the long pairs as a list; the default
    // operator does not, and none is stored for it.
    const NeighborList long_pairs = params_.pressure_operator == PressureOperator::Laplacian
                                        ? search.list_within(ps.x, params_.w_laplacian.re)
                                        : NeighborList{};
    assemble_pressure_system(ps, near, long_pairs, params_, dt, div_, system_, solver_->needs_matrix());
    if (solver_->uses_compact_operator()) assemble_compact_operator(ps, near, params_, system_);
  }
  {
    const auto solve_start = PhaseTimer::Clock::now();
    PressureOperatorView op;
    op.size = system_.b.size();
    op.compact = solver_->uses_compact_operator() ? &system_.compact : nullptr;
    if (op.compact && params_.amg_on_sparsified) {
      op.sparsified = [this](CsrMatrix& m) { assemble_sparsified_operator(system_, m); };
    }
    if (system_.assembled) {
      op.matrix = &system_.a;
      op.apply = [this](const Eigen::VectorXd& x, Eigen::VectorXd& y) { y.noalias() = system_.a * x; };
    } else {
      op.apply = [this](const Eigen::VectorXd& x, Eigen::VectorXd& y) {
        apply_pressure_operator(system_, x, y, grad_p_);  // free until the correction
      };
    }
    stats.solve = solver_->solve(op, system_.b, system_.x);
    const double solve_seconds = std::chrono::duration<double>(PhaseTimer::Clock::now() - solve_start).count();
    timer.add(Phase::PpeSetup, stats.solve.setup_seconds);
    timer.add(Phase::PpeSolve, solve_seconds - stats.solve.setup_seconds);
    stats.unknowns = system_.unknowns;
    if (!stats.solve.converged) {
      throw SimulationFault(
          "ppe_not_converged",
          fmt::format("pressure Poisson equation did not converge: solver '{}' stopped after {} "
                      "iterations at relative residual {:.3e} (tolerance {:.1e}, {} unknowns)",
                      solver_->name(), stats.solve.iterations, stats.solve.residual,
                      params_.solver_tolerance, stats.unknowns));
    }
  }

  // 4. Pressures on particles: negative ones clamped (the paper's default), p = 0 on the free
  //    surface; dummies carry their wall particle's pressure (for output and the eq. 6 operator).
  {
    auto t = timer.scope(Phase::Correction);
    const bool clamp = params_.clamp_negative_pressure;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t r = system_.row_of[i];
      if (r >= 0 && static_cast<std::size_t>(r) >= system_.unknowns) {  // prescribed (film)
        ps.p_solved[i] = ps.p[i];
        continue;
      }
      double p = r >= 0 ? system_.x[system_.slot_of[i]] : 0.0;
      ps.p_solved[i] = p;
      if (clamp && p < 0.0) p = 0.0;
      ps.p[i] = p;
    }
    std::size_t surface = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.kind[i] == Kind::Dummy) ps.p[i] = ps.mirror[i] >= 0 ? ps.p[ps.mirror[i]] : 0.0;
      surface += ps.surface[i] && ps.kind[i] == Kind::Fluid;
    }
    stats.surface_particles = surface;

    // 5. Correction: u = u* - dt/rho grad p, r = r* + dt (u - u*).
    grad_p_.resize(n);  // the solve used it as scratch (no reallocation: it held n before)
    pressure_gradient(ps, near, params_, system_, grad_p_);
    const double c = dt / params_.density;
#pragma omp parallel for schedule(static)
    for (std::size_t i = fb; i < n; ++i) {
      const Vec<D> du = -c * grad_p_[i];
      ps.v[i] = u_star_[i] + du;
      ps.x[i] += dt * du;
    }
    if (params_.wall_guard) {
      stats.wall_corrections = keep_fluid_off_walls(ps, near, params_.spacing, &stats.wall_corrections_by_solid);
    }
    // The bodies' own step places their particles from the poses it integrates.
    std::copy(solid_x_.begin(), solid_x_.end(), ps.x.begin());
  }
  return stats;
}

template class FluidSolver<2>;
template class FluidSolver<3>;

}  // namespace mpsdem
