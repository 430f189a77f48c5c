#pragma once
// The pressure Poisson equation (eq. 8) as a symmetric positive definite system A p = b over the
// unknowns: fluid and wall particles not on the free surface (p = 0 there, Dirichlet) and not in
// a contact film (their pressure is prescribed beforehand, a Dirichlet value); dummy particles
// are outside the system.
//
// Two discretisations of the Laplacian on the left of eq. 8 (docs/theory.md, "The PPE operator"):
//  - Laplacian: eq. 6 with lambda of eq. 7, as the paper writes it.
//  - Consistent: D D^T + beta * (eq. 6), where D is the divergence of eq. 5 and -D^T is exactly
//    the gradient of eq. 4 (with dummy pressure 0), so the correction u = u* - dt/rho grad p is a
//    true discrete projection (it never removes more divergence than there is). The eq. 6 part
//    damps the pressure modes that D^T cannot see.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mpsdem/mps/operators.hpp"
#include "mpsdem/mps/parameters.hpp"
#include "mpsdem/mps/pressure_solver.hpp"

namespace mpsdem {

// Eq. 5 as a sparse operator from fluid velocities to divergence at the unknowns:
// <div u>_row = sum_k coef_k . u_{fluid k} + (terms of solid velocities, known).
template <int D>
struct DivergenceOperator {
  std::vector<std::size_t> offsets;  // per row
  std::vector<std::uint32_t> fluid;  // fluid particle index (absolute)
  std::vector<Vec<D>> coef;          // [1/m]
  // D^T needs no transpose for most of its entries: the fluid-fluid coefficients are
  // antisymmetric (coef(r, f) = -coef(f, r), exactly), so column f is read from row f. Kept
  // apart, per fluid particle (index - fluid_begin), only what row f cannot give: the wall rows
  // that see f, and all rows that see f when f is not a row itself (a free-surface particle).
  std::vector<std::size_t> x_offsets;
  std::vector<std::uint32_t> x_row;
  std::vector<Vec<D>> x_coef;
};

template <int D>
struct PressureSystem {
  // The linear system, one slot per non-dummy particle in particle order; slots of particles
  // that are not unknowns are decoupled rows (a diagonal, b = 0: their pressure, 0 or the film's,
  // is not read from the solution).
  // A = D D^T + beta eq. 6 (consistent) or eq. 6 (laplacian), assembled only when asked: the
  // consistent A is also the product apply_pressure_operator computes from div and compact.
  bool assembled = true;
  CsrMatrix a;                             // [1/m^2], empty when not assembled
  CsrMatrix compact;                       // [1/m^2] eq. 6 at re_density, same slots (see below)
  double stabiliser_share = 0.0;           // beta / (1 + beta): A's eq. 6 part is this much of compact
  Eigen::VectorXd b;                       // [Pa/m^2] (decoupled rows: 0)
  double identity_diagonal = 1.0;          // [1/m^2] of the decoupled rows (p = 0, prescribed)
  Eigen::VectorXd x;                       // [Pa], warm start on entry to the solver
  std::vector<std::int32_t> slot_of;       // particle -> slot, -1 for dummies
  std::vector<std::uint32_t> slot_particle;  // slot -> particle
  std::size_t fluid_begin = 0;             // of the particle set the system was built for
  // The rows of eq. 8 and of D: unknowns first, then prescribed (film) pressures.
  std::size_t unknowns = 0;                // rows [0, unknowns) are solved
  std::vector<std::int32_t> row_of;        // particle -> row, -1 when p = 0 or a dummy
  std::vector<std::uint32_t> particle_of;  // row -> particle
  DivergenceOperator<D> div;               // over all rows; filled for the consistent operator
  // The gradient's correction matrix C per fluid particle (index - fluid_begin): the gradient is
  // -C D^T p and A = D C D^T + stabiliser; empty: C = I (eq. 4 as the paper writes it).
  std::vector<Mat<D>> correction;
  // gradient_correction = "moment_matrix_pairs": C per fluid particle, set by system_divergence,
  // from which D's pairs are weighted (K_ij, gradient_correction.hpp); `correction` stays empty.
  std::vector<Mat<D>> pair_correction;
  // apply_pressure_operator's scratch: its argument by particle (0 where not an unknown), so
  // that D^T reads it with one index and no test per entry.
  mutable std::vector<double> x_by_particle;
};

struct PressureSource {
  double density;  // rho
  double dt;
  double gamma;    // eq. 8 blend
  double n0;       // at the number-density radius
  double expansion_weight = 1.0;  // the density term's weight where n < n0 (1: the paper's)
};

// The right-hand side of eq. 8 at one particle [Pa/m^2]. Where the number density is below n0
// the density term is weighted by expansion_weight (MpsParameters, docs/theory.md).
inline double mixed_source(const PressureSource& s, double div_u, double n) {
  const double deviation = n >= s.n0 ? n - s.n0 : s.expansion_weight * (n - s.n0);
  return (1.0 - s.gamma) * s.density / s.dt * div_u -
         s.gamma * s.density / (s.dt * s.dt) * deviation / s.n0;
}

// <div u>_i at every particle as the system's D sees it (rows of dummies: 0): eq. 5, or with
// gradient_correction = "moment_matrix_pairs" eq. 5 weighted pair by pair, after setting
// sys.pair_correction at the particles' present positions. Call it before
// assemble_pressure_system, at the same positions.
template <int D>
void system_divergence(const ParticleSet<D>& ps, const NeighborList& near, const MpsParameters<D>& params,
                       const std::vector<Vec<D>>& u, PressureSystem<D>& sys, std::vector<double>& out);

// divergence: <div u*>_i for every particle (from system_divergence); ps.n and ps.surface at the
// predicted positions. x is set to the particles' last solved pressure, before clamping (warm start).
// near: pairs within re_density; nl: pairs within re_laplacian (read by the paper's operator only).
// with_matrix: assemble A (solvers that need its entries); without, only D, b and x (the
// consistent operator's product then comes from apply_pressure_operator, after
// assemble_compact_operator). The paper's "laplacian" operator is always assembled.
template <int D>
void assemble_pressure_system(const ParticleSet<D>& ps, const NeighborList& near, const NeighborList& nl,
                              const MpsParameters<D>& params, double dt,
                              const std::vector<double>& divergence, PressureSystem<D>& sys,
                              bool with_matrix = true);

// y = A x for the consistent operator without its matrix: D (D^T x) over the unknowns' rows plus
// stabiliser_share times the compact operator, the decoupled rows' diagonal; scratch: per-fluid
// work space. Equal to the assembled A x up to round-off (tests/unit/test_pressure_operator.cpp).
template <int D>
void apply_pressure_operator(const PressureSystem<D>& sys, const Eigen::VectorXd& x, Eigen::VectorXd& y,
                             std::vector<Vec<D>>& scratch);

// sys.compact: eq. 6 with the number-density kernel (re_density: about a quarter of the
// consistent operator's non-zeros), scaled by 1 + laplacian_weight like A's smooth part, with A's
// unknowns and identity rows; symmetric positive definite and close to A in spectrum, so an AMG
// hierarchy built on it preconditions A about as well as one built on A (docs/theory.md).
// Called after assemble_pressure_system, which sets the slots and rows.
template <int D>
void assemble_compact_operator(const ParticleSet<D>& ps, const NeighborList& near,
                               const MpsParameters<D>& params, PressureSystem<D>& sys);

// m = A restricted to the compact operator's pattern (the pairs within re_density), each row's
// dropped entries added to its diagonal, so that the row sums (A's action on a constant, the
// smooth mode AMG must keep) are A's: the matrix amg-cg builds its hierarchy on. As a
// preconditioner for A it needs a third fewer CG iterations than the compact operator itself
// (Heinrich at l0 = 0.01 m, first 300 steps: 10.4 against 15.8), and it does not degrade as the
// particles leave their lattice (the compact eq. 6 and D D^T drift apart there). Called after
// assemble_compact_operator; from D (matrix-free) or from the assembled A.
template <int D>
void assemble_sparsified_operator(const PressureSystem<D>& sys, CsrMatrix& m);

// grad p at the fluid particles, the one that matches the assembled operator: -D^T p for the
// consistent operator, eq. 4 (dummies carrying their wall particle's pressure) for the Laplacian.
// near: pairs within re_density. With negative pressures kept and params.tensile_control, then
// switch_tensile_pairs.
template <int D>
void pressure_gradient(const ParticleSet<D>& ps, const NeighborList& near,
                       const MpsParameters<D>& params, const PressureSystem<D>& sys,
                       std::vector<Vec<D>>& grad);

// Tensile instability control (Sun et al. 2018, the delta-plus-SPH TIC; the fix the paper names,
// after Lyu et al. 2021): every fluid particle with p_i < 0 takes the (p_j - p_i) form of eq. 4
// instead of (p_j + p_i), whose 2 p_i part would pull particles in tension towards their
// neighbours (they clump and open voids). grad holds eq. 4's (p_j + p_i) gradient on entry, times
// the gradient correction C_i when one is given (per fluid particle, as PressureSystem::correction),
// or with each pair weighted by K_ij when pair_correction is (PressureSystem::pair_correction).
template <int D>
void switch_tensile_pairs(const ParticleSet<D>& ps, const NeighborList& near, const MpsParameters<D>& params,
                          std::vector<Vec<D>>& grad, const std::vector<Mat<D>>* correction = nullptr,
                          const std::vector<Mat<D>>* pair_correction = nullptr);

}  // namespace mpsdem
