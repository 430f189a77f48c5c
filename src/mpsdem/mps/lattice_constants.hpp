#pragma once
// n0, lambda (eq. 7) and the free-surface reference |F0|, measured on a full-support lattice.
#include "mpsdem/core/vec.hpp"

namespace mpsdem {

// The lattice the fluid starts on. Under pressure the square (cubic) lattice buckles in shear and
// re-packs in the first tenths of a second; the close-packed ones are stable (docs/theory.md).
enum class FluidArrangement {
  Square,     // the paper's square (2D) or cubic (3D) lattice of spacing l0 (default)
  Hexagonal,  // 2D: rows offset by half a spacing, l0^2 per particle; n0 and lambda from it
  Fcc         // 3D: face-centred cubic, l0^3 per particle; n0 and lambda from it
};

// The case file's name of an arrangement (numerics.initial_arrangement).
inline const char* arrangement_name(FluidArrangement a) {
  switch (a) {
    case FluidArrangement::Hexagonal: return "hexagonal";
    case FluidArrangement::Fcc: return "fcc";
    default: return "square";
  }
}

struct LatticeConstants {
  double n0;        // number density of an interior particle, eq. 3 summed over neighbours
  double lambda;    // eq. 7 [m^2]
  double f0;        // |F| of eq. (asymmetry) for a particle on a flat free surface, dimensionless
};

// On the lattice of `arrangement` with l0^D per particle, kernel radius re. For Fcc, `fcc_steps` is
// the cubic grid's step along each axis (zero: fcc_step(l0) along all, the undistorted lattice).
template <int D>
LatticeConstants lattice_constants(double l0, double re,
                                   FluidArrangement arrangement = FluidArrangement::Square,
                                   const Vec<D>& fcc_steps = Vec<D>::Zero());

// The 2D hexagonal lattice with l0^2 per particle: spacing along a row, and between rows (every
// other row offset by half a spacing).
struct HexagonalSpacing {
  double along;
  double between;
};
HexagonalSpacing hexagonal_spacing(double l0);

// The 3D face-centred cubic lattice with l0^3 per particle: the nodes h (i, j, k) of a cubic grid
// of step h = 4^(1/3) l0 / 2 whose index sum i + j + k is even (nearest neighbours h sqrt 2 apart).
double fcc_step(double l0);

}  // namespace mpsdem
