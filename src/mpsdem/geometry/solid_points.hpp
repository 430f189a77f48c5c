#pragma once
// Solid boundaries as particles: one wall layer (pressure solved there) and dummy layers behind it
// (number density only), on the side away from the fluid. Every particle carries a cell of size
// l0 around it, so the wall layer sits half a spacing inside the solid: the surface the user draws
// is where the solid's cells meet the fluid's (whose particles sit at cell centres too), a body's
// DEM spheres of radius l0/2 touch exactly at its outline, and its pressure panels tile it.
#include <vector>

#include "mpsdem/core/vec.hpp"
#include "mpsdem/particles/particle_set.hpp"

namespace mpsdem {

template <int D>
struct SolidPoint {
  Vec<D> x;
  Vec<D> normal;         // unit, pointing into the fluid (wall layer); zero for dummies until assigned
  int layer;             // 0: wall particle, >= 1: dummy
  int segment = 0;       // polyline segment or box face the point lies on
  bool vertex = false;   // a polyline vertex (its normal is the mean of the two segments')
  double spacing = 0.0;  // distance to the neighbouring points along the surface [m]
  int source = 0;        // which wall (or body) it came from
};

// 2D polyline: points spaced ~l0 along copies of the wall offset by (k + 1/2) l0 into the solid
// (mitred corners); k = 0 is the wall layer.
std::vector<SolidPoint<2>> polyline_points(const std::vector<Vec<2>>& pts, bool fluid_left,
                                           bool closed, double l0, int layers);

// A 2D profile's points (x, z) extruded along y: copies at the centres of the cells of size
// ~l0 tiling [y_range[0], y_range[1]], normals (n_x, 0, n_z); segment, vertex and layer kept.
std::vector<SolidPoint<3>> extrude_points(const std::vector<SolidPoint<2>>& profile, const Vec<2>& y_range, double l0);

// Axis-aligned tank, open at the top (last axis): the inner faces are min/max, the particles at
// the centres of the cells outside them. Faces (segment): 2a for the low side of axis a, 2a + 1 for
// the high side; the floor is 2(D-1).
template <int D>
std::vector<SolidPoint<D>> box_tank_points(const Vec<D>& min, const Vec<D>& max, double l0, int layers);

// A solid box (a body): particles at the centres of the cells tiling it; the outermost ring is
// the wall layer (outward normals), `layers` more rings inside.
template <int D>
std::vector<SolidPoint<D>> box_body_points(const Vec<D>& min, const Vec<D>& max, double l0, int layers);

// A solid prism (a 3D body drawn as an x-z outline extruded over y_range): the outline's inward
// rings (polyline_points, to the middle) in each cell of size ~l0 tiling the width; a point's layer
// is the smaller of its ring and its cell's distance from the nearer end. Side-face points keep
// the outline's segment (vertex: the corner of the segment before it too); end-face points have
// segment outline.size() (at y_min) and outline.size() + 1 (at y_max). Wall-layer normals point out.
std::vector<SolidPoint<3>> prism_body_points(const std::vector<Vec<2>>& outline, const Vec<2>& y_range, double l0,
                                             int layers);

// Appends the points as Wall/Dummy particles of `body`: drops points closer than 0.5 l0 to an
// earlier one (lower layers first), gives each dummy the nearest wall particle as its mirror.
// Returns the points kept, in particle order (the first is particle `ps.size()` before the call).
template <int D>
std::vector<SolidPoint<D>> append_solid(ParticleSet<D>& ps, std::vector<SolidPoint<D>> points, double l0,
                                        std::int32_t body);

// Dummy layers needed to complete the kernel support of wall and fluid particles.
int default_dummy_layers(double re_density, double re_laplacian);

}  // namespace mpsdem
