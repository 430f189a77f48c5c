#pragma once
// Everything the fluid step needs to know, in SI units, with the derived lattice constants.
#include <algorithm>
#include <string>

#include "mpsdem/core/vec.hpp"
#include "mpsdem/mps/kernel.hpp"
#include "mpsdem/mps/lattice_constants.hpp"

namespace mpsdem {

// The discrete Laplacian on the left of eq. 8 (see pressure_equation.hpp and docs/theory.md).
enum class PressureOperator {
  Consistent,  // D D^T + laplacian_weight * eq. 6: an exact projection, stable (default)
  Laplacian    // eq. 6 alone, as the paper writes it
};

// The gradient of eq. 4 as the paper writes it, or corrected to first order by the moment matrix
// (gradient_correction.hpp; consistent operator only).
enum class GradientCorrection {
  None,               // eq. 4 (default)
  MomentMatrix,       // C_i = M_i^-1 times eq. 4, inside the projection (A = D C D^T + beta L)
  MomentMatrixPairs   // each pair of eq. 4 and eq. 5 weighted by K_ij = (C_i + C_j) / 2 (A = D_K D_K^T + beta L)
};

// The case file's name of a gradient correction (numerics.gradient_correction).
inline const char* gradient_correction_name(GradientCorrection c) {
  switch (c) {
    case GradientCorrection::MomentMatrix: return "moment_matrix";
    case GradientCorrection::MomentMatrixPairs: return "moment_matrix_pairs";
    default: return "none";
  }
}

template <int D>
struct MpsParameters {
  double spacing = 0.0;            // l0 [m]
  double density = 1000.0;         // rho [kg/m^3]
  double viscosity = 1.0e-6;       // nu, kinematic [m^2/s]
  Vec<D> gravity = Vec<D>::Zero(); // [m/s^2]
  double re_density = 2.1;         // influence radius for n, gradient, divergence, in l0
  double re_laplacian = 4.0;       // influence radius for the Laplacian, in l0
  double gamma = 0.01;             // weight of the density-deviation source in eq. 8
  // > 0: gamma holds at dt = spacing / gamma_speed and scales as dt^2 at other steps, so that the
  // stiffness of the density correction (gamma l0^2 / dt^2) does not depend on dt (theory.md).
  double gamma_speed = 0.0;        // [m/s]
  // The density term's weight where n < n0, as a fraction of its weight where n > n0: where the
  // particles cannot reach n0 (the layer under a rising body, the layers below a free surface)
  // the full term turns their deficit into a lasting suction (theory.md). 1 = the paper's.
  double expansion_weight = 1.0;
  double surface_density = 0.80;   // n/n0 below this: free surface
  double surface_check = 0.97;     // n/n0 below this: free surface if |F| > asymmetry * |F0|
  double surface_asymmetry = 0.9;
  bool clamp_negative_pressure = true;
  // With negative pressures kept: particles with p < 0 take the (p_j - p_i) gradient
  // (switch_tensile_pairs in pressure_equation.hpp).
  bool tensile_control = true;
  // The free surface's p = 0 at the particle centres (the paper's), or at the surface half a
  // spacing out along the surface normal n: p = max(0, -rho (l0/2) g.n) on surface particles
  // (rho g l0/2 under a level surface, 0 on a vertical one); theory.md, "Free-surface pressure".
  bool surface_pressure_hydrostatic = false;
  bool contact_film = true;        // prescribed wet-film pressure where two solids touch
  bool wall_guard = true;          // fluid centres past a solid's wall-particle layer are put back (wall_guard.hpp)
  PressureOperator pressure_operator = PressureOperator::Consistent;
  double laplacian_weight = 1.0;   // beta: weight of eq. 6 in the consistent operator
  GradientCorrection gradient_correction = GradientCorrection::None;
  // moment_matrix_pairs only: each fluid-solid pair acts along the solid particle's normal
  // (pair_offset in gradient_correction.hpp), so a wall pushes only across itself.
  bool normal_wall_pairs = false;
  // With a gradient correction: eq. 4 uncorrected (C = I) on free-surface particles and their
  // fluid neighbours (numerics.near_surface_gradient = "plain"; gradient_correction.hpp).
  bool plain_gradient_near_surface = false;
  FluidArrangement arrangement = FluidArrangement::Square;
  // Fcc: the cubic grid's step along each axis, fitted to the water's extent by the case reader
  // (fit_fcc_fill in setup/read_case.cpp); zero: fcc_step(spacing) along all.
  Vec<D> fcc_steps = Vec<D>::Zero();
  std::string pressure_solver = "cg-jacobi";
  double solver_tolerance = 1.0e-8;  // relative residual |b - Ax| / |b|
  int solver_max_iterations = 2000;
  int amg_reuse = 10;              // amg-cg: rebuild the AMG hierarchy every amg_reuse steps
  // amg-cg: set the hierarchy up on A sparsified onto the compact pattern (fewer iterations, one
  // more matrix kept) or on the compact operator itself (the least memory).
  bool amg_on_sparsified = true;

  // The weight of the density term of eq. 8 at a step dt.
  double gamma_at(double dt) const {
    if (gamma_speed <= 0.0) return gamma;
    const double r = gamma_speed * dt / spacing;
    return std::min(1.0, gamma * r * r);
  }

  // Derived by finalize().
  Kernel w_density{0.0};
  Kernel w_laplacian{0.0};
  LatticeConstants density_constants{};    // n0 and |F0| at re_density
  LatticeConstants laplacian_constants{};  // n0 and lambda at re_laplacian

  void finalize() {
    w_density = Kernel{re_density * spacing};
    w_laplacian = Kernel{re_laplacian * spacing};
    density_constants = lattice_constants<D>(spacing, w_density.re, arrangement, fcc_steps);
    laplacian_constants = lattice_constants<D>(spacing, w_laplacian.re, arrangement, fcc_steps);
  }
  double n0() const { return density_constants.n0; }
  // The fluid lattice's grid step along each axis: l0 (square), the fcc grid's (fitted or not).
  Vec<D> fluid_grid_steps() const {
    if (arrangement != FluidArrangement::Fcc) return Vec<D>::Constant(spacing);
    return fcc_steps.isZero() ? Vec<D>::Constant(fcc_step(spacing)) : fcc_steps;
  }
  // The volume of one fluid particle at the start: l0^D, except on a fitted fcc fill, whose grid is
  // stretched per axis (two grid cells per particle).
  double particle_volume() const {
    if (arrangement != FluidArrangement::Fcc) return std::pow(spacing, D);
    return 2.0 * fluid_grid_steps().prod();
  }
  // Solids closer than this are in a contact film (mps/contact_film.hpp).
  double film_radius() const { return 2.5 * spacing; }
  double cutoff() const {
    return std::max({w_density.re, w_laplacian.re, contact_film ? film_radius() : 0.0});
  }
};

}  // namespace mpsdem
