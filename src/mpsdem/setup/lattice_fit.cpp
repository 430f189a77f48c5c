#include "mpsdem/setup/lattice_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mpsdem/geometry/polygon.hpp"

namespace mpsdem {

namespace {

// An axis-aligned face of a wall or a body (`solid`, e.g. "wall 'tank'"): the plane x[axis] = at,
// the fluid on the side `side` (+1 or -1), over the box [lo, hi] in the other coordinates.
template <int D>
struct Face {
  std::string solid;
  int axis;
  double at;
  int side;
  Vec<D> lo, hi;
};

template <int D>
std::vector<Face<D>> axis_aligned_faces(const WallSpec<D>& w, const char* solid = "wall") {
  std::vector<Face<D>> faces;
  const double inf = std::numeric_limits<double>::infinity();
  if (w.type == WallSpec<D>::Type::BoxTank) {
    for (int a = 0; a < D; ++a) {
      for (int s : {+1, -1}) {
        if (a == D - 1 && s < 0) continue;  // open at the top
        Face<D> f{fmt::format("wall '{}'", w.name), a, s > 0 ? w.min[a] : w.max[a], s, w.min, w.max};
        faces.push_back(f);
      }
    }
    return faces;
  }
  // Polylines: 2D points, or a 3D x-z profile extruded over y_range.
  std::vector<Vec<2>> pts;
  if constexpr (D == 2) {
    for (const auto& p : w.points) pts.push_back(p);
  } else {
    pts = w.profile;
  }
  const std::size_t segments = pts.size() < 2 ? 0 : pts.size() - (w.closed ? 0 : 1);
  for (std::size_t s = 0; s < segments; ++s) {
    const Vec<2> p = pts[s], q = pts[(s + 1) % pts.size()];
    const Vec<2> t = q - p;
    const double len = t.norm();
    if (len == 0.0) continue;
    const Vec<2> left(-t.y() / len, t.x() / len);
    const Vec<2> fluid = w.fluid_left ? left : Vec<2>(-left);
    int axis2 = -1;  // in the 2D profile's coordinates
    if (std::abs(fluid.x()) > 1.0 - 1e-9) axis2 = 0;
    if (std::abs(fluid.y()) > 1.0 - 1e-9) axis2 = 1;
    if (axis2 < 0) continue;
    const int other2 = 1 - axis2;
    Vec<D> lo = Vec<D>::Constant(-inf), hi = Vec<D>::Constant(inf);
    const int axis = D == 2 ? axis2 : (axis2 == 0 ? 0 : 2);
    const int other = D == 2 ? other2 : (other2 == 0 ? 0 : 2);
    lo[other] = std::min(p[other2], q[other2]);
    hi[other] = std::max(p[other2], q[other2]);
    if constexpr (D == 3) {
      lo[1] = w.y_range[0];
      hi[1] = w.y_range[1];
    }
    faces.push_back(Face<D>{fmt::format("{} '{}'", solid, w.name), axis, p[axis2], fluid[axis2] > 0 ? +1 : -1, lo, hi});
  }
  return faces;
}

// A body's axis-aligned faces, the fluid outside: a polygon (a 3D prism's profile) as a closed
// polyline with the fluid on its outer side; a box not turned at the start by its six faces.
template <int D>
std::vector<Face<D>> axis_aligned_faces(const BodySpec<D>& b) {
  if (b.shape == BodySpec<D>::Shape::Mound) return {};  // curved: no face for the lattice to meet
  if (b.shape == BodySpec<D>::Shape::Box) {
    std::vector<Face<D>> faces;
    if (b.rotation_angle != 0.0) return faces;
    const std::string solid = fmt::format("body '{}'", b.name);
    for (int a = 0; a < D; ++a) {
      for (int s : {-1, +1}) faces.push_back(Face<D>{solid, a, s < 0 ? b.min[a] : b.max[a], s, b.min, b.max});
    }
    return faces;
  }
  WallSpec<D> outline;
  outline.name = b.name;
  outline.closed = true;
  // Counter-clockwise (positive area): the inside on each edge's left, the fluid on its right.
  if constexpr (D == 2) {
    outline.points = b.polygon;
    outline.fluid_left = polygon_area(b.polygon) < 0.0;
  } else {
    outline.profile = b.profile;
    outline.y_range = b.y_range;
    outline.fluid_left = polygon_area(b.profile) < 0.0;
  }
  return axis_aligned_faces(outline, "body");
}

}  // namespace

template <int D>
std::vector<std::string> lattice_fit_warnings(const Scene<D>& scene) {
  const auto& ps = scene.particles;
  const double l0 = scene.spec.mps.spacing;
  static const char* axes = "xyz";
  std::vector<std::string> out;
  std::vector<Face<D>> faces;
  for (const auto& wall : scene.spec.walls) {
    for (auto& f : axis_aligned_faces(wall)) faces.push_back(std::move(f));
  }
  for (const auto& body : scene.spec.bodies) {
    for (auto& f : axis_aligned_faces(body)) faces.push_back(std::move(f));
  }
  for (const auto& f : faces) {
    // Along the face: the vertical for a side wall, x for a floor. Fluid touching the face over
    // less than a few spacings of it (where a ramp meets the face) is shaped by the other wall.
    const int along = f.axis == D - 1 ? 0 : D - 1;
    double nearest = std::numeric_limits<double>::infinity();
    double from = nearest, to = -nearest;
    for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
      const double s = f.side * (ps.x[i][f.axis] - f.at);
      if (s <= 0.0 || s >= 2.0 * l0) continue;
      bool inside = true;
      for (int a = 0; a < D; ++a) {
        if (a != f.axis && (ps.x[i][a] < f.lo[a] || ps.x[i][a] > f.hi[a])) inside = false;
      }
      if (!inside) continue;
      nearest = std::min(nearest, s);
      from = std::min(from, ps.x[i][along]);
      to = std::max(to, ps.x[i][along]);
    }
    // Where the first layer fits: half a cell from the face (the fcc grid's step along the axis).
    const auto& m = scene.spec.mps;
    const bool square = m.arrangement == FluidArrangement::Square;
    const double fits = m.arrangement != FluidArrangement::Fcc ? 0.5 * l0 : 0.5 * m.fluid_grid_steps()[f.axis];
    if (!std::isfinite(nearest) || to - from < 4.0 * l0 || std::abs(nearest - fits) <= 0.05 * l0) continue;
    out.push_back(fmt::format(
        "{}: the fluid's nearest particles lie {:.3g} l0 from its face at {} = {:g} m ({:.3g} l0 when the "
        "lattice fits): the water {} when the run starts; {}put numerics.lattice_anchor on this face",
        f.solid, nearest / l0, axes[f.axis], f.at, fits / l0,
        nearest > fits ? fmt::format("leaves a {:.2g} l0 gap there and slumps into it", (nearest - fits) / l0)
                       : "is packed against it",
        // A close-packed lattice's layers repeat at another step than l0: only the anchor (or, for
        // fcc, the default fill fitted to the water's extent) fits it.
        square ? "make the distance between faces a whole number of spacings, or " : ""));
  }
  return out;
}

template std::vector<std::string> lattice_fit_warnings<2>(const Scene<2>&);
template std::vector<std::string> lattice_fit_warnings<3>(const Scene<3>&);

}  // namespace mpsdem
