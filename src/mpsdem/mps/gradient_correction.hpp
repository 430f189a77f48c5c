#pragma once
// The first-order correction of the MPS gradient (numerics.gradient_correction = "moment_matrix";
// docs/theory.md, "A strained arrangement is stiff"). Eq. 4 on an arrangement that is not the
// undeformed lattice returns M grad p for a linear field, with the moment matrix
//   M_i = d/n0 sum_j W_ij r_ij r_ij^T / |r_ij|^2   (I on the full lattice),
// so a wave that strains the arrangement meets a restoring force (M - I) rho g that a fluid does
// not have. C_i = M_i^-1 (the corrective matrix of Khayyer & Gotoh 2011) takes it away. It is
// applied inside the consistent projection (pressure_equation.hpp): gradient -C D^T p and
// A = D C D^T + beta L, still symmetric positive definite and still an exact projection; or pair
// by pair (pair_weight below).
#include <vector>

#include "mpsdem/core/vec.hpp"
#include "mpsdem/mps/kernel.hpp"
#include "mpsdem/neighbors/neighbor_list.hpp"
#include "mpsdem/particles/particle_set.hpp"

namespace mpsdem {

// M's eigenvalues are raised to at least this before inverting: a particle with less than half
// its support in some direction (a free-surface particle has about 0.55 normal to the surface, a
// splash less) gets at most twice eq. 4's gradient there, not an unbounded one.
inline constexpr double kMomentMatrixFloor = 0.5;

// The offset r_ij = x_j - x_i of a pair as the corrected operators use it: with normal wall pairs
// (numerics.wall_pairs = "normal"), a fluid-solid pair's is projected on the solid particle's
// normal n, (r_ij . n) n. A wall of particles is corrugated: the tangential parts of its pairs
// cancel only where a fluid particle sits symmetrically among them, so fluid sliding along it is
// pushed back and forth, which turns a wave's motion into particle noise (the standing wave in a
// 3D tank four spacings wide kept 0.27 of its amplitude per period). Projected, the wall pushes
// only across itself and the divergence sees only the motion across it; the pair stays
// antisymmetric (one n for both orders), and M built from the same offsets keeps the corrected
// gradient exact for linear fields along a flat wall. docs/theory.md, "Walls that push only across".
template <int D>
Vec<D> pair_offset(const ParticleSet<D>& ps, std::size_t i, std::size_t j, const Vec<D>& rij, bool normal_wall_pairs) {
  if (!normal_wall_pairs) return rij;
  const bool fi = ps.is_fluid(i), fj = ps.is_fluid(j);
  if (fi == fj) return rij;
  const Vec<D>& n = ps.normal[fi ? j : i];
  return rij.dot(n) * n;
}

// C_i for every fluid particle (index - fluid_begin) from its neighbours of every kind within
// the kernel's radius (the pairs of eq. 4, their offsets by pair_offset); near: pairs within at
// least w.re. With plain_near_surface (numerics.near_surface_gradient = "plain"), C_i = I on a
// free-surface particle and on a fluid particle with one within re: there the moment matrix lacks
// the support above the surface and C_i up to doubles eq. 4 along the normal, which loosened the
// layers under a 3D surface (docs/theory.md, "The corrected gradient next to the free surface").
template <int D>
void moment_matrix_correction(const ParticleSet<D>& ps, const NeighborList& near, const Kernel& w, double n0,
                              std::vector<Mat<D>>& correction, bool normal_wall_pairs = false,
                              bool plain_near_surface = false);

// Whether fluid particle i is on the free surface or has a free-surface fluid particle within
// the kernel's radius (the particles plain_near_surface leaves uncorrected).
template <int D>
bool near_free_surface(const ParticleSet<D>& ps, const NeighborList& near, const Kernel& w, std::size_t i) {
  if (ps.surface[i]) return true;
  for (std::uint32_t j : near.of(i)) {
    if (ps.kind[j] == Kind::Fluid && ps.surface[j] && w((ps.x[j] - ps.x[i]).norm()) > 0.0) return true;
  }
  return false;
}

// numerics.gradient_correction = "moment_matrix_pairs": instead of correcting each particle's sum,
// each pair of eq. 5 (and so of eq. 4, its negative transpose) is weighted by
//   K_ij = (C_i + C_j) / 2   between two fluid particles, the fluid one's C_i with a solid one,
// symmetric in i and j. D keeps its antisymmetry, so -D^T stays exactly the gradient whose work on
// a motion with D u = 0 is zero (the projection cannot add kinetic energy), the pressure forces
// stay pairwise opposite (momentum), and where C varies slowly both are first-order consistent
// (docs/theory.md, "The corrected gradient, pair by pair").
template <int D>
Mat<D> pair_weight(const ParticleSet<D>& ps, const std::vector<Mat<D>>& correction, std::size_t i, std::size_t j) {
  const std::size_t fb = ps.fluid_begin;
  const bool fi = ps.is_fluid(i), fj = ps.is_fluid(j);
  if (fi && fj) return 0.5 * (correction[i - fb] + correction[j - fb]);
  if (fi) return correction[i - fb];
  if (fj) return correction[j - fb];
  return Mat<D>::Identity();
}

// Eq. 5 weighted pair by pair: <div u>_i = d/n0 sum_j (u_j - u_i) . K_ij (r_j - r_i) W / r_ij^2,
// over neighbours of every kind, for every particle that is not a dummy (the rows of eq. 8).
template <int D>
void pair_weighted_divergence(const ParticleSet<D>& ps, const NeighborList& near, const Kernel& w, double n0,
                              const std::vector<Mat<D>>& correction, const std::vector<Vec<D>>& u,
                              std::vector<double>& out, bool normal_wall_pairs = false);

}  // namespace mpsdem
