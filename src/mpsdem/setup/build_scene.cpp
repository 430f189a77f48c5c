#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include "mpsdem/core/error.hpp"
#include "mpsdem/geometry/point_grid.hpp"
#include "mpsdem/geometry/polygon.hpp"
#include "mpsdem/geometry/solid_points.hpp"
#include "mpsdem/mps/lattice_constants.hpp"
#include "mpsdem/setup/scene.hpp"

#include <map>
#include <tuple>

namespace mpsdem {

template <int D>
std::size_t Scene<D>::dem_particles(std::size_t body) const {
  std::size_t n = 0;
  for (const auto& sp : dem.spheres()) n += sp.body == body;
  return n;
}

template <int D>
SceneCounts Scene<D>::counts() const {
  SceneCounts c;
  for (Kind k : particles.kind) {
    if (k == Kind::Fluid) ++c.fluid;
    else if (k == Kind::Wall) ++c.wall;
    else ++c.dummy;
  }
  return c;
}

template <int D>
double estimate_particle_count(const CaseSpec<D>& spec) {
  const double l0 = spec.mps.spacing;
  const int layers = default_dummy_layers(spec.mps.re_density, spec.mps.re_laplacian);
  double count = 0.0;
  for (const auto& r : spec.fluid_regions) {
    double vol = 1.0;
    if (r.type == FluidRegionSpec<D>::Type::Box) {
      vol = (r.max - r.min).prod();
    } else if constexpr (D == 2) {
      vol = std::abs(polygon_area(r.polygon));
    } else {
      vol = std::abs(polygon_area(r.profile)) * (r.y_range[1] - r.y_range[0]);
    }
    count += vol / std::pow(l0, D);
  }
  for (const auto& w : spec.walls) {
    const int lay = (w.layers > 0 ? w.layers : layers) + 1;
    if (w.type == WallSpec<D>::Type::Polyline) {
      double len = 0.0;
      for (std::size_t k = 0; k + 1 < w.points.size(); ++k) len += (w.points[k + 1] - w.points[k]).norm();
      for (std::size_t k = 0; k + 1 < w.profile.size(); ++k) len += (w.profile[k + 1] - w.profile[k]).norm();
      count += lay * len / l0 * (D == 2 ? 1.0 : (w.y_range[1] - w.y_range[0]) / l0);
    } else {
      const Vec<D> e = w.max - w.min;
      double area = 0.0;  // faces in contact with the fluid (no lid)
      if constexpr (D == 2) {
        area = e[0] + 2.0 * e[1];
      } else {
        area = e[0] * e[1] + 2.0 * e[2] * (e[0] + e[1]);
      }
      count += lay * area / std::pow(l0, D - 1);
    }
  }
  return count;
}

template <int D>
void check_case_size(const CaseSpec<D>& spec) {
  const double count = estimate_particle_count(spec);
  const double bytes = count * kBytesPerParticleEstimate;
  if (count > spec.max_particles) {
    throw InputError("numerics.spacing",
                     fmt::format("spacing {} m would create about {:.3g} particles (about {:.3g} GiB), "
                                 "more than numerics.max_particles = {:.3g}",
                                 spec.mps.spacing, count, bytes / 1073741824.0, spec.max_particles));
  }
  const double phys = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (phys > 0 && bytes > 0.8 * phys) {
    throw InputError("numerics.spacing",
                     fmt::format("spacing {} m would create about {:.3g} particles needing about {:.3g} GiB, "
                                 "more than this machine's memory ({:.3g} GiB)",
                                 spec.mps.spacing, count, bytes / 1073741824.0, phys / 1073741824.0));
  }
}

namespace {

// Inside (or within tol of) a fluid region's or body's polygon: 2D `polygon`, 3D `profile` (x-z)
// extruded over `y_range`.
template <class Spec, int D>
bool inside_drawn_polygon(const Spec& s, const Vec<D>& p, double tol) {
  if constexpr (D == 2) {
    return point_in_polygon(s.polygon, p, tol);
  } else {
    return p[1] >= s.y_range[0] - tol && p[1] <= s.y_range[1] + tol &&
           point_in_polygon(s.profile, Vec<2>(p[0], p[2]), tol);
  }
}

template <int D>
bool region_contains(const FluidRegionSpec<D>& r, const Vec<D>& p, double tol) {
  if (r.type == FluidRegionSpec<D>::Type::Polygon) return inside_drawn_polygon(r, p, tol);
  for (int d = 0; d < D; ++d) {
    if (p[d] < r.min[d] - tol || p[d] > r.max[d] + tol) return false;
  }
  return true;
}

// 2D hexagonal lattice nodes inside the regions: origin + (along (i + (j mod 2) / 2), between j).
template <int D>
std::vector<std::pair<Vec<D>, Vec<D>>> hexagonal_fluid_nodes(const CaseSpec<D>& spec) {
  const HexagonalSpacing h = hexagonal_spacing(spec.mps.spacing);
  const double tol = 1e-6 * spec.mps.spacing;
  const Vec<D>& o = spec.lattice_origin;
  std::set<std::pair<long, long>> seen;
  std::vector<std::pair<Vec<D>, Vec<D>>> out;
  for (const auto& r : spec.fluid_regions) {
    const Vec<D>& lo = r.min;  // a polygon's bounding box (read_case)
    const Vec<D>& hi = r.max;
    const long j0 = static_cast<long>(std::floor((lo[D - 1] - o[D - 1]) / h.between)) - 1;
    const long j1 = static_cast<long>(std::ceil((hi[D - 1] - o[D - 1]) / h.between)) + 1;
    const long i0 = static_cast<long>(std::floor((lo[0] - o[0]) / h.along)) - 1;
    const long i1 = static_cast<long>(std::ceil((hi[0] - o[0]) / h.along)) + 1;
    for (long j = j0; j <= j1; ++j) {
      for (long i = i0; i <= i1; ++i) {
        Vec<D> p = o;
        p[0] += h.along * (static_cast<double>(i) + 0.5 * static_cast<double>(std::labs(j) % 2));
        p[D - 1] += h.between * static_cast<double>(j);
        if (region_contains(r, p, tol) && seen.insert({i, j}).second) out.push_back({p, r.velocity});
      }
    }
  }
  return out;
}

// Lattice nodes origin + step k inside the regions, without duplicates where regions overlap: the
// square (cubic) lattice, step l0, or the face-centred cubic one, the grid's step along each axis
// fcc_steps (fit_fcc_fill in read_case.cpp) and only the nodes whose index sum is even.
template <int D>
std::vector<std::pair<Vec<D>, Vec<D>>> fluid_nodes(const CaseSpec<D>& spec) {
  if (spec.mps.arrangement == FluidArrangement::Hexagonal) return hexagonal_fluid_nodes(spec);
  const bool fcc = spec.mps.arrangement == FluidArrangement::Fcc;
  const Vec<D> step = spec.mps.fluid_grid_steps();
  const double tol = 1e-6 * step.minCoeff();
  std::set<std::array<long, D>> seen;
  std::vector<std::pair<Vec<D>, Vec<D>>> out;  // position, initial velocity
  for (const auto& r : spec.fluid_regions) {
    IVec<D> lo, hi;
    for (int d = 0; d < D; ++d) {
      lo[d] = static_cast<int>(std::ceil((r.min[d] - spec.lattice_origin[d]) / step[d] - 1e-6));
      hi[d] = static_cast<int>(std::floor((r.max[d] - spec.lattice_origin[d]) / step[d] + 1e-6));
    }
    IVec<D> k = lo;
    if ((hi.array() < lo.array()).any()) continue;
    while (true) {
      const Vec<D> p = spec.lattice_origin + step.cwiseProduct(k.template cast<double>());
      if ((!fcc || k.sum() % 2 == 0) && region_contains(r, p, tol)) {
        std::array<long, D> key;
        for (int d = 0; d < D; ++d) key[d] = k[d];
        if (seen.insert(key).second) out.push_back({p, r.velocity});
      }
      int d = 0;
      while (d < D && ++k[d] > hi[d]) {
        k[d] = lo[d];
        ++d;
      }
      if (d == D) break;
    }
  }
  return out;
}


// DEM membership of a point on a wall or body surface.
template <int D>
bool carries_dem(const SolidPoint<D>& p, const std::vector<int>& chosen, int segments) {
  if (p.layer != 0) return false;
  if (chosen.empty()) return true;
  const auto has = [&](int s) { return std::find(chosen.begin(), chosen.end(), s) != chosen.end(); };
  // A vertex starts segment p.segment and ends the previous one: it is a corner of both.
  return has(p.segment) || (p.vertex && has((p.segment + segments - 1) % segments));
}

// The DEM panels of a wall-layer point (see DemPanel): one on a flat part of the wall, one per
// flat part meeting at a corner, each reaching only to the corner. `surface` is the flat part.
// to_vertex (a body's convex outline, 2D): a corner point's panels reach from the vertex to half a
// spacing beyond the point's projection, so each face is covered exactly up to its ends, where
// the body's vertices take over (DemSystem; half panels left the last half spacing of one end of
// each face bare, which turned two blocks meeting face to face).
template <int D>
std::vector<DemPanel<D>> wall_panels(const WallSpec<D>& w, const SolidPoint<D>& p, double l0,
                                     bool to_vertex = false) {
  std::vector<DemPanel<D>> out;
  auto extent = [](double sigma, double h, bool whole) {
    if (whole) return std::pair<double, double>{-0.5 * h, 0.5 * h};
    return sigma > 0.0 ? std::pair<double, double>{0.0, 0.5 * h} : std::pair<double, double>{-0.5 * h, 0.0};
  };
  if constexpr (D == 2) {
    if (w.type == WallSpec<D>::Type::Polyline) {
      const std::size_t nv = w.points.size();
      const int ns = static_cast<int>(w.closed ? nv : nv - 1);
      auto seg = [&](int s, Vec<2>& dir, Vec<2>& n, double& h) {
        const Vec<2> a = w.points[s], b = w.points[(s + 1) % nv];
        dir = (b - a).normalized();
        const Vec<2> left(-dir.y(), dir.x());
        n = w.fluid_left ? left : Vec<2>(-left);
        h = (b - a).norm() / std::max(1L, std::lround((b - a).norm() / l0));
      };
      auto add = [&](int s, double lo, double hi, const Vec<2>& n) {
        DemPanel<2> pn{};
        pn.surface = static_cast<std::uint32_t>(s);
        pn.normal = n;
        pn.lo = Vec<1>(lo);
        pn.hi = Vec<1>(hi);
        out.push_back(pn);
      };
      Vec<2> dir, n;
      double h;
      const bool first_open = !w.closed && p.vertex && p.segment == 0 && (p.x - w.points[0]).norm() < 0.9 * l0;
      const bool last_open = !w.closed && p.vertex && (p.x - w.points[nv - 1]).norm() < 0.9 * l0;
      if (!p.vertex || first_open || last_open) {
        seg(p.segment, dir, n, h);
        add(p.segment, -0.5 * h, 0.5 * h, n);
        return out;
      }
      // A corner: the start of segment p.segment and the end of the one before.
      const int s_out = p.segment, s_in = (p.segment + ns - 1) % ns;
      const Vec<2> vertex = w.points[p.segment];
      auto vertex_extent = [&](const Vec<2>& normal, double hh) {
        const double c = (vertex - p.x).dot(Vec<2>(normal.y(), -normal.x()));  // the vertex's tangent coordinate
        return c < 0.0 ? std::pair<double, double>{c, 0.5 * hh} : std::pair<double, double>{-0.5 * hh, c};
      };
      seg(s_out, dir, n, h);
      auto [lo, hi] = to_vertex ? vertex_extent(n, h) : extent(Vec<2>(n.y(), -n.x()).dot(dir), h, false);
      add(s_out, lo, hi, n);
      seg(s_in, dir, n, h);
      std::tie(lo, hi) = to_vertex ? vertex_extent(n, h) : extent(Vec<2>(n.y(), -n.x()).dot(Vec<2>(-dir)), h, false);
      add(s_in, lo, hi, n);
      return out;
    }
  }
  if constexpr (D == 3) {
    if (w.type == WallSpec<D>::Type::Polyline) {
      // The profile's panels, stretched over the point's cell along y.
      WallSpec<2> profile;
      profile.points = w.profile;
      profile.closed = w.closed;
      profile.fluid_left = w.fluid_left;
      const SolidPoint<2> q{Vec<2>(p.x[0], p.x[2]), Vec<2>(p.normal[0], p.normal[2]), p.layer, p.segment, p.vertex,
                            p.spacing, p.source};
      const double width = w.y_range[1] - w.y_range[0];
      const double sy = width / std::max(1L, std::lround(width / l0));
      for (const auto& p2 : wall_panels(profile, q, l0)) {
        DemPanel<3> pn{};
        pn.surface = p2.surface;
        pn.normal = Vec<3>(p2.normal[0], 0.0, p2.normal[1]);
        // The 2D tangent (n_y, -n_x) of panel_coordinates<2>, and y: the panel's sides in 3D.
        const Vec<3> along(p2.normal[1], 0.0, -p2.normal[0]);
        pn.lo = Vec<2>::Constant(1e300);
        pn.hi = Vec<2>::Constant(-1e300);
        for (double a : {p2.lo[0], p2.hi[0]}) {
          for (double b : {-0.5 * sy, 0.5 * sy}) {
            const Vec<2> c = panel_coordinates<3>(Vec<3>(a * along + b * Vec<3>::UnitY()), pn.normal);
            pn.lo = pn.lo.cwiseMin(c);
            pn.hi = pn.hi.cwiseMax(c);
          }
        }
        out.push_back(pn);
      }
      return out;
    }
  }
  // Box tank: one panel per inner face the point lies on, clipped at the edges it shares.
  const double tol = 1e-6 * l0;
  auto cell = [&](int a) { return (w.max[a] - w.min[a]) / std::max(1L, std::lround((w.max[a] - w.min[a]) / l0)); };
  std::vector<std::pair<int, Vec<D>>> faces;  // face id, normal into the fluid
  for (int a = 0; a < D; ++a) {
    if (std::abs(p.x[a] - (w.min[a] - 0.5 * cell(a))) < tol) faces.push_back({2 * a, Vec<D>::Unit(a)});
    if (a < D - 1 && std::abs(p.x[a] - (w.max[a] + 0.5 * cell(a))) < tol) faces.push_back({2 * a + 1, Vec<D>(-Vec<D>::Unit(a))});
  }
  for (const auto& [f, n] : faces) {
    DemPanel<D> pn{};
    pn.surface = static_cast<std::uint32_t>(f);
    pn.normal = n;
    for (int k = 0; k < D - 1; ++k) {
      // The tangent axis k of this face, and whether another face of the point lies across it.
      Vec<D> t = Vec<D>::Zero();
      for (int a = 0; a < D; ++a) {
        Vec<D> probe = Vec<D>::Unit(a);
        if (std::abs(panel_coordinates<D>(probe, n)[k]) > 0.5) t = probe;
      }
      const int a = [&] { int m = 0; t.cwiseAbs().maxCoeff(&m); return m; }();
      const double h = cell(a);
      bool clipped = false;
      double sigma = 0.0;
      for (const auto& [g, m] : faces) {
        if (g != f && std::abs(m[a]) > 0.5) {
          clipped = true;
          sigma = panel_coordinates<D>(m, n)[k];
        }
      }
      const auto [lo, hi] = extent(sigma, h, !clipped);
      pn.lo[k] = lo;
      pn.hi[k] = hi;
    }
    out.push_back(pn);
  }
  return out;
}

// The faces a wall-layer point of a prism body lies on: side faces by the outline's segment
// (a vertex: the one before it too), the end faces (outline size, + 1) by the normal's y part.
template <int D>
std::vector<int> prism_faces(const BodySpec<D>& b, const SolidPoint<D>& p) {
  std::vector<int> f;
  if constexpr (D == 3) {
    const int nv = static_cast<int>(b.profile.size());
    const bool side = std::hypot(p.normal[0], p.normal[2]) > 1e-9;
    if (side) {
      f.push_back(p.segment);
      if (p.vertex) f.push_back((p.segment + nv - 1) % nv);
    }
    if (p.normal[1] < -1e-9) f.push_back(nv);
    if (p.normal[1] > 1e-9) f.push_back(nv + 1);
  }
  return f;
}

// Whether a body's surface point is one of its DEM spheres (dem_segments).
template <int D>
bool body_point_carries_dem(const BodySpec<D>& b, const SolidPoint<D>& p, int segments) {
  if (D == 3 && b.shape == BodySpec<D>::Shape::Polygon) {
    if (p.layer != 0) return false;
    if (b.dem_segments.empty()) return true;
    for (int f : prism_faces(b, p)) {
      if (std::find(b.dem_segments.begin(), b.dem_segments.end(), f) != b.dem_segments.end()) return true;
    }
    return false;
  }
  return carries_dem(p, b.dem_segments, segments);
}

// Pressure panels of a body (eq. 14: n ds per wall particle) that tile its drawn outline: each
// face's area n_f A_f is shared among the wall particles on it, a particle on k faces taking a
// 1/k share on each. Sum over the body: the exact closed-surface integral.
template <int D>
std::vector<Vec<D>> body_panels(const BodySpec<D>& b, const std::vector<SolidPoint<D>>& pts) {
  std::vector<Vec<D>> panel(pts.size(), Vec<D>::Zero());
  // faces[f] = (normal * area); on[k] = faces particle k lies on
  std::vector<Vec<D>> face_vec;
  std::vector<std::vector<int>> on(pts.size());
  if constexpr (D == 2) {
    if (b.shape == BodySpec<D>::Shape::Polygon) {
      const std::size_t nv = b.polygon.size();
      const bool ccw = polygon_area(b.polygon) > 0.0;
      for (std::size_t e = 0; e < nv; ++e) {
        const Vec<2> d = b.polygon[(e + 1) % nv] - b.polygon[e];
        const Vec<2> out = ccw ? Vec<2>(d.y(), -d.x()) : Vec<2>(-d.y(), d.x());  // |out| = edge length
        face_vec.push_back(out);
      }
      for (std::size_t k = 0; k < pts.size(); ++k) {
        if (pts[k].layer != 0) continue;
        on[k].push_back(pts[k].segment);
        if (pts[k].vertex) on[k].push_back(static_cast<int>((pts[k].segment + nv - 1) % nv));
      }
    }
  }
  if constexpr (D == 3) {
    if (b.shape == BodySpec<D>::Shape::Polygon) {
      const std::size_t nv = b.profile.size();
      const bool ccw = polygon_area(b.profile) > 0.0;
      const double width = b.y_range[1] - b.y_range[0];
      for (std::size_t e = 0; e < nv; ++e) {
        const Vec<2> d = b.profile[(e + 1) % nv] - b.profile[e];
        const Vec<2> out = ccw ? Vec<2>(d.y(), -d.x()) : Vec<2>(-d.y(), d.x());  // |out| = edge length
        face_vec.push_back(width * Vec<3>(out.x(), 0.0, out.y()));
      }
      const double area = std::abs(polygon_area(b.profile));
      face_vec.push_back(-area * Vec<3>::UnitY());
      face_vec.push_back(area * Vec<3>::UnitY());
      for (std::size_t k = 0; k < pts.size(); ++k) {
        if (pts[k].layer == 0) on[k] = prism_faces(b, pts[k]);
      }
    }
  }
  if (b.shape == BodySpec<D>::Shape::Box) {
    const Vec<D> e = b.max - b.min;
    for (int a = 0; a < D; ++a) {
      const double area = e.prod() / e[a];
      face_vec.push_back(-area * Vec<D>::Unit(a));
      face_vec.push_back(area * Vec<D>::Unit(a));
    }
    for (std::size_t k = 0; k < pts.size(); ++k) {
      if (pts[k].layer != 0) continue;
      // Faces the particle lies on: its outward normal's non-zero components.
      Vec<D> n = pts[k].normal;
      for (int a = 0; a < D; ++a) {
        if (n[a] < -1e-9) on[k].push_back(2 * a);
        if (n[a] > 1e-9) on[k].push_back(2 * a + 1);
      }
    }
  }
  std::vector<double> weight(face_vec.size(), 0.0);
  for (const auto& f : on)
    for (int fi : f) weight[fi] += 1.0 / f.size();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    for (int fi : on[k]) panel[k] += face_vec[fi] * (1.0 / on[k].size()) / weight[fi];
  }
  return panel;
}

// The rotation a box body is drawn with (rotation_angle about its axis), body to world.
template <int D>
Orientation<D> initial_orientation(const BodySpec<D>& b) {
  if constexpr (D == 2) {
    return b.rotation_angle;
  } else {
    return Eigen::Quaterniond(Eigen::AngleAxisd(b.rotation_angle, b.rotation_axis));
  }
}

// rot: the body's rotation at t = 0 (body to world; a box's rotation_angle).
template <int D>
bool inside_body(const BodySpec<D>& b, const Mat<D>& rot, const Vec<D>& p, double tol) {
  if (b.shape == BodySpec<D>::Shape::Polygon) return inside_drawn_polygon(b, p, tol);
  if (b.shape == BodySpec<D>::Shape::Mound) {
    if constexpr (D == 3) return b.mound.inside(rot.transpose() * (p - b.base_centre), tol);
    return false;
  }
  // A box: p in the box's own frame, about its centre.
  const Vec<D> c = 0.5 * (b.min + b.max);
  const Vec<D> q = c + rot.transpose() * (p - c);
  for (int d = 0; d < D; ++d) {
    if (q[d] < b.min[d] - tol || q[d] > b.max[d] + tol) return false;
  }
  return true;
}

// Within tol of the body's drawn outline (its surface), on either side.
template <int D>
bool on_body_outline(const BodySpec<D>& b, const Mat<D>& rot, const Vec<D>& p, double tol) {
  if (b.shape != BodySpec<D>::Shape::Polygon) return inside_body(b, rot, p, tol) && !inside_body(b, rot, p, -tol);
  if constexpr (D == 2) {
    return near_polygon_outline(b.polygon, p, tol);
  } else {
    if (!inside_body(b, rot, p, tol)) return false;
    return std::abs(p[1] - b.y_range[0]) <= tol || std::abs(p[1] - b.y_range[1]) <= tol ||
           near_polygon_outline(b.profile, Vec<2>(p[0], p[2]), tol);
  }
}

// Mass, centre of mass and inertia of a uniform body.
template <int D>
void mass_properties(const BodySpec<D>& b, RigidBody<D>& body) {
  if (b.shape == BodySpec<D>::Shape::Mound) {
    if constexpr (D == 3) {
      const MoundMass m = mound_mass(b.mound);
      body.volume = m.volume;
      body.volume_inertia = m.volume_inertia;
      body.mass = b.mass > 0.0 ? b.mass : b.density * m.volume;
      body.inertia = (body.mass / m.volume) * m.volume_inertia;
      body.state.position = b.base_centre + initial_orientation(b).toRotationMatrix() * m.centroid;
    }
    return;
  }
  if (b.shape == BodySpec<D>::Shape::Polygon) {
    if constexpr (D == 2) {
      const PolygonMass m = polygon_mass(b.polygon);
      const double rho = b.mass > 0.0 ? b.mass / m.area : b.density;
      body.mass = rho * m.area;
      body.inertia = rho * m.polar_moment;
      body.volume = m.area;
      body.volume_inertia = m.polar_moment;
      body.state.position = m.centroid;
    } else {
      // A prism of width w: the section's second moments S (in x, z) times w, plus the width's own
      // A w^3 / 12 about x and z.
      const PolygonMass m = polygon_mass(b.profile);
      const double w = b.y_range[1] - b.y_range[0];
      const Mat<2>& sm = m.second_moment;
      body.volume = m.area * w;
      body.volume_inertia = Mat<3>::Zero();
      body.volume_inertia(0, 0) = w * sm(1, 1) + m.area * w * w * w / 12.0;
      body.volume_inertia(1, 1) = w * (sm(0, 0) + sm(1, 1));
      body.volume_inertia(2, 2) = w * sm(0, 0) + m.area * w * w * w / 12.0;
      body.volume_inertia(0, 2) = body.volume_inertia(2, 0) = -w * sm(0, 1);
      body.mass = b.mass > 0.0 ? b.mass : b.density * body.volume;
      body.inertia = (body.mass / body.volume) * body.volume_inertia;
      body.state.position = Vec<3>(m.centroid.x(), 0.5 * (b.y_range[0] + b.y_range[1]), m.centroid.y());
    }
    return;
  }
  const Vec<D> e = b.max - b.min;
  const double volume = e.prod();
  body.mass = b.mass > 0.0 ? b.mass : b.density * volume;
  body.volume = volume;
  body.state.position = 0.5 * (b.min + b.max);
  if constexpr (D == 2) {
    body.volume_inertia = volume * (e[0] * e[0] + e[1] * e[1]) / 12.0;
  } else {
    body.volume_inertia = Mat<3>::Zero();
    body.volume_inertia(0, 0) = volume * (e[1] * e[1] + e[2] * e[2]) / 12.0;
    body.volume_inertia(1, 1) = volume * (e[0] * e[0] + e[2] * e[2]) / 12.0;
    body.volume_inertia(2, 2) = volume * (e[0] * e[0] + e[1] * e[1]) / 12.0;
  }
  body.inertia = (body.mass / volume) * body.volume_inertia;
}

}  // namespace

template <int D>
Scene<D> build_scene(const CaseSpec<D>& spec) {
  check_case_size(spec);
  Scene<D> scene;
  scene.spec = spec;
  const double l0 = spec.mps.spacing;
  const int auto_layers = default_dummy_layers(spec.mps.re_density, spec.mps.re_laplacian);
  scene.dummy_layers = auto_layers;
  auto& ps = scene.particles;

  // DEM materials by name.
  std::vector<std::string> materials;
  auto material_id = [&](const std::string& m) {
    auto it = std::find(materials.begin(), materials.end(), m);
    if (it != materials.end()) return static_cast<int>(it - materials.begin());
    materials.push_back(m);
    return static_cast<int>(materials.size() - 1);
  };
  std::vector<DemPanel<D>> panels;
  std::vector<DemSphere<D>> spheres;
  std::vector<std::vector<Vec<D>>> vertices(spec.bodies.size());  // of faced bodies, body frame

  // Fixed walls: all in one group, so touching walls share particles instead of doubling them.
  std::vector<SolidPoint<D>> solid;
  for (std::size_t w = 0; w < spec.walls.size(); ++w) {
    const auto& ws = spec.walls[w];
    const int layers = ws.layers > 0 ? ws.layers : auto_layers;
    std::vector<SolidPoint<D>> pts;
    if (ws.type == WallSpec<D>::Type::Polyline) {
      if constexpr (D == 2) {
        pts = polyline_points(ws.points, ws.fluid_left, ws.closed, l0, layers);
      } else {
        pts = extrude_points(polyline_points(ws.profile, ws.fluid_left, ws.closed, l0, layers), ws.y_range, l0);
      }
    }
    if (ws.type == WallSpec<D>::Type::BoxTank) pts = box_tank_points<D>(ws.min, ws.max, l0, layers);
    for (auto& p : pts) p.source = static_cast<int>(w);
    solid.insert(solid.end(), pts.begin(), pts.end());
  }
  const auto kept = append_solid(ps, std::move(solid), l0, kNoBody);
  for (const auto& p : kept) scene.fixed_wall_of.push_back(p.source);
  // A wall probe's box must hold some of its wall's particles (or it would measure nothing).
  for (std::size_t k = 0; k < spec.probes.size(); ++k) {
    const auto& pr = spec.probes[k];
    if (pr.wall < 0 || !pr.in_box) continue;
    const bool any = std::any_of(kept.begin(), kept.end(), [&](const SolidPoint<D>& p) {
      return p.source == pr.wall && in_box(p.x, pr.box_min, pr.box_max);
    });
    if (!any) {
      throw InputError(fmt::format("probes[{}].min", k),
                       fmt::format("the box holds none of wall '{}''s particles (they sit up to {} l0 behind its "
                                   "drawn surface)", spec.walls[pr.wall].name,
                                   (spec.walls[pr.wall].layers > 0 ? spec.walls[pr.wall].layers : auto_layers) + 0.5));
    }
  }
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const auto& p = kept[i];
    const auto& ws = spec.walls[p.source];
    if (p.layer != 0) continue;
    // One panel per flat part the point lies on, of that part's material (none: no panel).
    for (auto pn : wall_panels(ws, p, l0)) {
      const std::string& m = segment_material(ws, static_cast<int>(pn.surface));
      if (m.empty()) continue;
      ps.dem[i] = 1;
      pn.particle = static_cast<std::uint32_t>(i);
      pn.material = material_id(m);
      pn.surface = static_cast<std::uint32_t>(p.source) * kPartsPerOwner + pn.surface;
      panels.push_back(pn);
    }
  }

  // Bodies: boundary particles and dummy layers inside, each body one contiguous range.
  for (std::size_t b = 0; b < spec.bodies.size(); ++b) {
    const auto& bs = spec.bodies[b];
    const int layers = bs.layers > 0 ? bs.layers : auto_layers;
    std::vector<SolidPoint<D>> pts;
    int segments = 2 * D;
    if (bs.shape == BodySpec<D>::Shape::Polygon) {
      if constexpr (D == 2) {
        // The fluid is outside: on the right of a counter-clockwise outline.
        pts = polyline_points(bs.polygon, polygon_area(bs.polygon) < 0.0, true, l0, layers);
        segments = static_cast<int>(bs.polygon.size());
      } else {
        // One cell across would leave the two end faces in one layer of particles.
        if (bs.y_range[1] - bs.y_range[0] < 1.5 * l0) {
          throw InputError(fmt::format("bodies[{}].y_range", b),
                           fmt::format("the prism is {:.4g} m wide, less than 1.5 particle spacings ({:.4g} m)",
                                       bs.y_range[1] - bs.y_range[0], 1.5 * l0));
        }
        pts = prism_body_points(bs.profile, bs.y_range, l0, layers);
        segments = static_cast<int>(bs.profile.size()) + 2;
      }
    }
    if (bs.shape == BodySpec<D>::Shape::Box) pts = box_body_points<D>(bs.min, bs.max, l0, layers);
    if (bs.shape == BodySpec<D>::Shape::Mound) {
      // Thinner, its middle would be one particle whose two faces' panels cancel (no load).
      if (bs.mound.thickness < 2.0 * l0) {
        throw InputError(fmt::format("bodies[{}].thickness", b),
                         fmt::format("the mound is {:.4g} m thick, less than 2 particle spacings ({:.4g} m)",
                                     bs.mound.thickness, 2.0 * l0));
      }
      if constexpr (D == 3) pts = mound_body_points(bs.mound, l0, layers);
      segments = 2;
    }
    RigidBody<D> body;
    body.name = bs.name;
    mass_properties(bs, body);
    // The mound's points, drawn about its base's centre, moved to sit about its centre of mass.
    Vec<D> mound_shift = Vec<D>::Zero();
    if constexpr (D == 3) {
      if (bs.shape == BodySpec<D>::Shape::Mound) mound_shift = body.state.position - mound_mass(bs.mound).centroid;
    }
    for (auto& p : pts) p.x += mound_shift;
    // The particles are generated unrotated, in the body's frame; place_particles turns them.
    if (bs.shape != BodySpec<D>::Shape::Polygon) {
      body.state.orientation = initial_orientation(bs);
    } else if constexpr (D == 3) {
      body.state.orientation = Eigen::Quaterniond::Identity();
    }
    body.state.velocity = bs.velocity;
    body.state.omega = bs.angular_velocity;
    body.fixed_translation = bs.fixed_translation;
    body.fixed_rotation = bs.fixed_rotation;
    body.begin = ps.size();
    const auto body_pts = append_solid(ps, std::move(pts), l0, static_cast<std::int32_t>(b));
    body.end = ps.size();
    if (bs.shape == BodySpec<D>::Shape::Mound) {
      if constexpr (D == 3) {
        std::vector<SolidPoint<D>> drawn = body_pts;
        for (auto& p : drawn) p.x -= mound_shift;
        body.local_panel = mound_panels(bs.mound, drawn, l0);
      }
    } else {
      body.local_panel = body_panels(bs, body_pts);
    }
    // A 2D polygon body's faces are panels too, for other bodies to slide along (dem_system.hpp):
    // those wall_panels gives its outline as a closed polyline, and its vertices.
    WallSpec<D> outline;
    if constexpr (D == 2) {
      if (!bs.material.empty() && bs.shape == BodySpec<D>::Shape::Polygon) {
        for (const auto& v : bs.polygon) vertices[b].push_back(v - body.state.position);
        outline.type = WallSpec<2>::Type::Polyline;
        outline.points = bs.polygon;
        outline.closed = true;
        outline.fluid_left = polygon_area(bs.polygon) < 0.0;  // as polyline_points was called above
      }
    }
    for (std::size_t k = 0; k < body_pts.size(); ++k) {
      body.local_x.push_back(body_pts[k].x - body.state.position);
      body.local_normal.push_back(ps.normal[body.begin + k]);
      if (!bs.material.empty() && body_point_carries_dem(bs, body_pts[k], segments)) {
        ps.dem[body.begin + k] = 1;
        spheres.push_back({static_cast<std::uint32_t>(b), body.local_x.back(), spec.dem.radius * l0,
                           material_id(bs.material)});
        if constexpr (D == 2) {
          if (!vertices[b].empty()) {
            for (auto pn : wall_panels(outline, body_pts[k], l0, /*to_vertex=*/true)) {
              pn.particle = static_cast<std::uint32_t>(body.begin + k);
              pn.body = static_cast<std::int32_t>(b);
              pn.local = body.local_x.back();
              pn.material = material_id(bs.material);
              pn.surface = kBodySurfaces + static_cast<std::uint32_t>(b) * kPartsPerOwner + pn.surface;
              panels.push_back(pn);
            }
          }
        }
      }
    }
    // Corners: the wall particle nearest a corner sits r / sin(half angle) inside it, so a sharp
    // corner would sink that far into what it hits (1.6 r for the 45 degree corner of a wedge). A
    // smaller DEM-only sphere tucked into the corner, touching both faces from inside, brings the
    // contact to within 0.1 l0 of the tip without sticking out of the faces.
    // A prism (3D) gets the same corner spheres along each of its edges, one per cell of its width.
    if (!bs.material.empty() && bs.shape == BodySpec<D>::Shape::Polygon) {
      std::vector<Vec<2>> section;
      if constexpr (D == 2) {
        section = bs.polygon;
      } else {
        section = bs.profile;
      }
      const std::size_t nv = section.size();
      const double r = spec.dem.radius * l0;
      const bool ccw = polygon_area(section) > 0.0;
      for (std::size_t v = 0; v < nv; ++v) {
        const int prev = static_cast<int>((v + nv - 1) % nv), next = static_cast<int>(v);
        const bool chosen = bs.dem_segments.empty() ||
                            std::find(bs.dem_segments.begin(), bs.dem_segments.end(), prev) != bs.dem_segments.end() ||
                            std::find(bs.dem_segments.begin(), bs.dem_segments.end(), next) != bs.dem_segments.end();
        if (!chosen) continue;
        const Vec<2> e_in = (section[v] - section[(v + nv - 1) % nv]).normalized();
        const Vec<2> e_out = (section[(v + 1) % nv] - section[v]).normalized();
        auto outward = [&](const Vec<2>& e) { return ccw ? Vec<2>(e.y(), -e.x()) : Vec<2>(-e.y(), e.x()); };
        const Vec<2> bisector = (outward(e_in) + outward(e_out)).normalized();
        const double s_half = std::clamp(bisector.dot(outward(e_in)), 0.05, 1.0);  // sin(half interior angle)
        if (s_half > 0.95) continue;  // nearly flat: the wall particles cover it
        const double rc = std::min(r, 0.1 * l0 / (1.0 / s_half - 1.0));
        const Vec<2> centre = section[v] - (rc / s_half) * bisector;
        if constexpr (D == 2) {
          spheres.push_back({static_cast<std::uint32_t>(b), Vec<2>(centre - body.state.position), rc,
                             material_id(bs.material), true});
        } else {
          const double width = bs.y_range[1] - bs.y_range[0];
          const int n = std::max(1, static_cast<int>(std::lround(width / l0)));
          for (int j = 0; j < n; ++j) {
            const Vec<3> c(centre.x(), bs.y_range[0] + (j + 0.5) * width / n, centre.y());
            spheres.push_back({static_cast<std::uint32_t>(b), Vec<3>(c - body.state.position), rc,
                               material_id(bs.material), true});
          }
        }
      }
    }
    body.place_particles(ps);
    scene.bodies.push_back(std::move(body));
  }

  std::map<std::pair<int, int>, ContactParameters> pairs;
  for (const auto& c : spec.dem.contacts) pairs[std::minmax(material_id(c.a), material_id(c.b))] = c.parameters;
  scene.dem = DemSystem<D>(spec.dem.radius * l0, std::move(panels), std::move(spheres), std::move(pairs),
                           materials, std::move(vertices));

  // Place bodies at the contact distance: a body drawn touching (or overlapping) a wall is moved
  // out along the wall's normal, so it starts neither with a spring kick nor with a fall
  // (NUMERICS trap 2).
  scene.initial_shift.assign(scene.bodies.size(), Vec<D>::Zero());
  if (spec.dem.separate_initial_overlap && !scene.dem.empty()) {
    for (int iter = 0; iter < 4; ++iter) {
      const auto shift = scene.dem.initial_separation(ps, scene.bodies);
      bool moved = false;
      for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
        if (shift[b].norm() <= 1e-9 * l0) continue;
        scene.bodies[b].state.position += shift[b];
        scene.initial_shift[b] += shift[b];
        scene.bodies[b].place_particles(ps);
        moved = true;
      }
      if (!moved) break;
    }
  }

  // Fluid: lattice nodes outside the bodies and not closer than the clearance to any solid.
  ps.fluid_begin = ps.size();
  const double clearance = spec.fluid_clearance * l0 * (1.0 - 1e-6);
  PointGrid<D> solids(std::max(l0, clearance));
  for (std::size_t i = 0; i < ps.fluid_begin; ++i) solids.insert(ps.x[i], i);
  std::vector<Mat<D>> body_rotation;
  for (const auto& body : scene.bodies) body_rotation.push_back(body.rotation());
  // A gap between two solids (a wall and a body, two bodies) holds fluid only if it is at least
  // l0 wide, so its fluid sits at least l0 from the solid particles on both sides (they sit l0/2
  // behind the surfaces). A node nearer than that to two solids lies in a narrower gap: where a
  // body is drawn on a slanted wall (Heinrich's wedge on its ramp), nodes on the zero-width contact
  // line were kept at 0.52 l0 from both and, squeezed at the first steps, stayed inside the wedge
  // at 23 kPa for the whole run (l0 = 0.01 m), or were pushed behind the ramp (3D).
  auto in_narrow_gap = [&](const Vec<D>& p) {
    std::int32_t first = -2;
    bool two = false;
    solids.for_each_within(p, l0 * (1.0 - 1e-6), [&](std::size_t i, double) {
      if (first == -2) first = ps.body[i];
      two = two || ps.body[i] != first;
    });
    return two;
  };
  for (const auto& [p, v] : fluid_nodes(spec)) {
    if (clearance > 0.0 && solids.any_within(p, clearance)) continue;
    if (!spec.bodies.empty() && in_narrow_gap(p)) continue;
    // A node on a body's outline (to round-off) gets fluid, as one on a wall's line does (its cell
    // half in the solid either way). Without the margin, round-off in the lattice's origin decided
    // it node by node (Heinrich's wedge top at l0 = 0.02 m: 0, 5 or 7 of its 25 nodes kept, and the
    // slide's drop at 0.8 s moved by up to 11 %).
    bool in_body = false;
    for (std::size_t b = 0; b < spec.bodies.size() && !in_body; ++b) {
      Vec<D> q = p - scene.initial_shift[b];  // the body outline as placed
      in_body = inside_body(spec.bodies[b], body_rotation[b], q, 0.0) &&
                !on_body_outline(spec.bodies[b], body_rotation[b], q, 1e-6 * l0);
    }
    if (in_body) continue;
    ps.add(p, Kind::Fluid);
    ps.v.back() = v;
  }
  return scene;
}

template struct Scene<2>;
template struct Scene<3>;
template double estimate_particle_count<2>(const CaseSpec<2>&);
template double estimate_particle_count<3>(const CaseSpec<3>&);
template void check_case_size<2>(const CaseSpec<2>&);
template void check_case_size<3>(const CaseSpec<3>&);
template Scene<2> build_scene<2>(const CaseSpec<2>&);
template Scene<3> build_scene<3>(const CaseSpec<3>&);

}  // namespace mpsdem
