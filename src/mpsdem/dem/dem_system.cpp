#include "mpsdem/dem/dem_system.hpp"

#include <algorithm>
#include <cmath>

#include "mpsdem/core/error.hpp"
#include "mpsdem/geometry/point_grid.hpp"

namespace mpsdem {

template <int D>
Vec<D - 1> panel_coordinates(const Vec<D>& t, const Vec<D>& n) {
  if constexpr (D == 2) {
    return Vec<1>(t.dot(Vec<2>(n.y(), -n.x())));
  } else {
    int axis = 0;
    n.cwiseAbs().minCoeff(&axis);
    const Vec<3> e1 = n.cross(Vec<3>::Unit(axis)).normalized();
    const Vec<3> e2 = n.cross(e1);
    return Vec<2>(t.dot(e1), t.dot(e2));
  }
}

template <int D>
bool DemSystem<D>::on_panel(const DemPanel<D>& pn, const Vec<D>& offset, double& along) const {
  along = offset.dot(pn.normal);
  const Vec<D - 1> c = panel_coordinates<D>(Vec<D>(offset - along * pn.normal), pn.normal);
  return (c.array() >= pn.lo.array()).all() && (c.array() < pn.hi.array()).all();
}

namespace {
// History keys: sphere index in the high half; the low half is the panel surface id, or the
// other sphere's index with the top bit set.
std::uint64_t panel_key(std::uint32_t sphere, std::uint32_t surface) {
  return (std::uint64_t{sphere} << 32) | surface;
}
std::uint64_t sphere_key(std::uint32_t a, std::uint32_t b) {
  return (std::uint64_t{std::min(a, b)} << 32) | 0x80000000u | std::max(a, b);
}
}  // namespace

template <int D>
DemSystem<D>::DemSystem(double radius, std::vector<DemPanel<D>> panels, std::vector<DemSphere<D>> spheres,
                        std::map<std::pair<int, int>, ContactParameters> pairs,
                        std::vector<std::string> materials)
    : radius_(radius),
      panels_(std::move(panels)),
      spheres_(std::move(spheres)),
      pairs_(std::move(pairs)),
      materials_(std::move(materials)) {}

template <int D>
const ContactParameters& DemSystem<D>::parameters(int a, int b) const {
  auto it = pairs_.find(std::minmax(a, b));
  if (it == pairs_.end()) {
    throw Error(fmt::format("no [[dem.contacts]] entry for materials '{}' and '{}'", materials_[a], materials_[b]));
  }
  return it->second;
}

template <int D>
void DemSystem<D>::prepare(const ParticleSet<D>& ps, const std::vector<RigidBody<D>>& bodies, double reach) {
  sphere_panel_.clear();
  sphere_sphere_.clear();
  if (spheres_.empty()) return;
  double max_half = 0.0;
  for (const auto& p : panels_) max_half = std::max({max_half, p.lo.cwiseAbs().maxCoeff(), p.hi.cwiseAbs().maxCoeff()});
  const double contact = 2.0 * radius_;  // no sphere is larger than the particles' radius
  const double r_panel = std::sqrt(contact * contact + max_half * max_half) + reach;
  const double r_sphere = contact + 2.0 * reach;
  const double cell = std::max(r_panel, r_sphere);
  PointGrid<D> grid(cell);
  for (std::size_t k = 0; k < panels_.size(); ++k) grid.insert(ps.x[panels_[k].particle], k);
  PointGrid<D> sgrid(cell);
  std::vector<Vec<D>> sx(spheres_.size());
  for (std::size_t s = 0; s < spheres_.size(); ++s) {
    const auto& body = bodies[spheres_[s].body];
    sx[s] = body.state.position + body.rotation() * spheres_[s].local;
    sgrid.insert(sx[s], s);
  }
  for (std::size_t s = 0; s < spheres_.size(); ++s) {
    grid.for_each_within(sx[s], r_panel, [&](std::size_t k, double) {
      if (has_pair(spheres_[s].material, panels_[k].material)) {
        sphere_panel_.emplace_back(static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(k));
      }
    });
    sgrid.for_each_within(sx[s], r_sphere, [&](std::size_t t, double) {
      if (t > s && spheres_[t].body != spheres_[s].body &&
          has_pair(spheres_[s].material, spheres_[t].material)) {
        sphere_sphere_.emplace_back(static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(t));
      }
    });
  }
  std::sort(sphere_panel_.begin(), sphere_panel_.end());
  std::sort(sphere_sphere_.begin(), sphere_sphere_.end());
}

template <int D>
void DemSystem<D>::forces(const ParticleSet<D>& ps, const std::vector<RigidBody<D>>& bodies, double dt,
                          std::vector<Wrench<D>>& normal, std::vector<Wrench<D>>& tangential,
                          std::vector<DemStats>& stats) {
  stats.assign(bodies.size(), DemStats{});
  normal.assign(bodies.size(), Wrench<D>{});
  tangential.assign(bodies.size(), Wrench<D>{});
  struct Hit {
    std::uint32_t a, b;  // sphere, panel or sphere
    bool panel;
    double overlap;
    Vec<D> n;     // from b to a
    Vec<D> at;    // contact point (the sphere centre for panels, the midpoint for two spheres)
  };
  std::vector<Hit> hits;
  std::vector<int> active(bodies.size(), 0);
  std::vector<Vec<D>> sx(spheres_.size());
  std::vector<Mat<D>> rot(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) rot[b] = bodies[b].rotation();
  for (std::size_t s = 0; s < spheres_.size(); ++s) {
    const auto& body = bodies[spheres_[s].body];
    sx[s] = body.state.position + rot[spheres_[s].body] * spheres_[s].local;
  }
  // Pass 1: geometry of the contacts, and the count per body (for restitution-based damping).
  for (const auto& [s, k] : sphere_panel_) {
    const auto& pn = panels_[k];
    double along = 0.0;
    if (!on_panel(pn, Vec<D>(sx[s] - ps.x[pn.particle]), along)) continue;
    const Vec<D>& n = pn.normal;
    const double contact = spheres_[s].radius + radius_;
    const double overlap = contact - along;
    if (overlap <= 0.0 || along < -contact) continue;  // apart, or through the wall
    hits.push_back({s, k, true, overlap, n, sx[s]});
    ++active[spheres_[s].body];
  }
  for (const auto& [s, t] : sphere_sphere_) {
    const Vec<D> d = sx[s] - sx[t];
    const double dist = d.norm();
    const double overlap = spheres_[s].radius + spheres_[t].radius - dist;
    if (overlap <= 0.0 || dist == 0.0) continue;
    hits.push_back({s, t, false, overlap, d / dist, 0.5 * (sx[s] + sx[t])});
    ++active[spheres_[s].body];
    ++active[spheres_[t].body];
  }
  // Pass 2: forces, histories, sums on the bodies.
  std::unordered_map<std::uint64_t, Vec<D>> next;
  next.reserve(hits.size());
  for (const auto& h : hits) {
    const auto& sa = spheres_[h.a];
    const auto& body_a = bodies[sa.body];
    const Vec<D> ra = sx[h.a] - body_a.state.position;
    Vec<D> v = body_a.point_velocity(ra);
    std::uint64_t key;
    const ContactParameters* cp;
    double m_eff;
    if (h.panel) {
      key = panel_key(h.a, panels_[h.b].surface);
      cp = &parameters(sa.material, panels_[h.b].material);
      m_eff = body_a.mass / active[sa.body];
    } else {
      const auto& sb = spheres_[h.b];
      const auto& body_b = bodies[sb.body];
      v -= body_b.point_velocity(sx[h.b] - body_b.state.position);
      key = sphere_key(h.a, h.b);
      cp = &parameters(sa.material, sb.material);
      m_eff = body_a.mass * body_b.mass / (body_a.mass + body_b.mass) /
              std::max(1, std::min(active[sa.body], active[sb.body]));
    }
    Vec<D> xi = Vec<D>::Zero();
    if (auto it = history_.find(key); it != history_.end()) xi = it->second;
    const auto f = linear_spring_dashpot<D>(*cp, cp->damping_for(m_eff), h.overlap, h.n, v, xi, dt);
    next[key] = xi;
    stats[sa.body].max_overlap = std::max(stats[sa.body].max_overlap, h.overlap);
    ++stats[sa.body].contacts;
    normal[sa.body].force += f.normal;
    normal[sa.body].moment += cross(Vec<D>(h.at - body_a.state.position), f.normal);
    tangential[sa.body].force += f.tangential;
    tangential[sa.body].moment += cross(Vec<D>(h.at - body_a.state.position), f.tangential);
    if (!h.panel) {
      const auto& sb = spheres_[h.b];
      stats[sb.body].max_overlap = std::max(stats[sb.body].max_overlap, h.overlap);
      ++stats[sb.body].contacts;
      ++stats[sa.body].body_contacts;
      ++stats[sb.body].body_contacts;
      const Vec<D> rb = h.at - bodies[sb.body].state.position;
      normal[sb.body].force -= f.normal;
      normal[sb.body].moment -= cross(rb, f.normal);
      tangential[sb.body].force -= f.tangential;
      tangential[sb.body].moment -= cross(rb, f.tangential);
    }
  }
  history_.swap(next);  // pairs that separated are forgotten
}

template <int D>
std::vector<Vec<D>> DemSystem<D>::initial_separation(const ParticleSet<D>& ps,
                                                     const std::vector<RigidBody<D>>& bodies) {
  // For each body: the shift along the mean normal of the touched panels that removes its
  // deepest overlap with fixed walls. Candidates from the grid search of prepare().
  std::vector<Vec<D>> shift(bodies.size(), Vec<D>::Zero());
  std::vector<Vec<D>> nsum(bodies.size(), Vec<D>::Zero());
  std::vector<double> deepest(bodies.size(), 0.0);
  prepare(ps, bodies, 0.0);
  for (const auto& [s, k] : sphere_panel_) {
    const auto& pn = panels_[k];
    const double contact = spheres_[s].radius + radius_;
    const auto& body = bodies[spheres_[s].body];
    const Vec<D> x = body.state.position + body.rotation() * spheres_[s].local;
    double along = 0.0;
    if (!on_panel(pn, Vec<D>(x - ps.x[pn.particle]), along)) continue;
    const double overlap = contact - along;
    if (overlap <= 0.0 || along < -contact) continue;
    nsum[spheres_[s].body] += pn.normal;
    deepest[spheres_[s].body] = std::max(deepest[spheres_[s].body], overlap);
  }
  sphere_panel_.clear();
  sphere_sphere_.clear();
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    if (deepest[b] > 0.0 && nsum[b].norm() > 0.0) {
      const Vec<D> n = nsum[b].normalized();
      shift[b] = deepest[b] * n;
    }
  }
  return shift;
}

template Vec<1> panel_coordinates<2>(const Vec<2>&, const Vec<2>&);
template Vec<2> panel_coordinates<3>(const Vec<3>&, const Vec<3>&);
template class DemSystem<2>;
template class DemSystem<3>;

}  // namespace mpsdem
