#include "mpsdem/coupling/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "mpsdem/bodies/hydrodynamic_loads.hpp"
#include "mpsdem/core/error.hpp"
#include "mpsdem/coupling/settling.hpp"

namespace mpsdem {

template <int D>
Simulation<D>::Simulation(Scene<D> scene)
    : scene_(std::move(scene)),
      fluid_(scene_.spec.mps),
      search_(scene_.spec.mps.cutoff(), scene_.spec.neighbor_skin * scene_.spec.mps.spacing,
              scene_.spec.mps.w_density.re) {
  auto& ps = scene_.particles;
  search_.update(ps.x, true);
  fluid_.update_density_and_surface(ps, search_.list());
  // The domain: the solids' bounding box with a margin, and one extra box height above for splashes.
  Vec<D> lo = Vec<D>::Constant(1e300), hi = Vec<D>::Constant(-1e300);
  const std::size_t fixed_end = scene_.bodies.empty() ? ps.fluid_begin : scene_.bodies.front().begin;
  for (std::size_t i = 0; i < (fixed_end > 0 ? fixed_end : ps.size()); ++i) {
    lo = lo.cwiseMin(ps.x[i]);
    hi = hi.cwiseMax(ps.x[i]);
  }
  const double margin = 2.0 * scene_.spec.mps.cutoff();
  domain_lo_ = lo - Vec<D>::Constant(margin);
  domain_hi_ = hi + Vec<D>::Constant(margin);
  domain_hi_[D - 1] += hi[D - 1] - lo[D - 1];
  loads_.assign(scene_.bodies.size(), BodyLoads<D>{});
  dem_stats_.assign(scene_.bodies.size(), DemStats{});
  wall_corrections_by_solid_.assign(1 + scene_.bodies.size(), 0);
  for (const auto& b : scene_.bodies) motion_origin_.push_back(b.state.position);  // before any resume

  warn_about_gamma();
  if (D == 3 && scene_.spec.mps.gradient_correction != GradientCorrection::None) {
    // Measured in the 3D box of still water (docs/validation.md): per particle (2026-12-18) floor
    // 0.965 of rho g H, profile 11 % off; pair by pair (2026-12-20) floor 1.001, profile 3.9 % off;
    // with the walls' pairs along their normals (2026-12-22) the 3D standing wave meets its targets,
    // the box's profile is 3.8 % off and its walls take 2.6 % (sides) and 5.1 % (all) too much.
    const bool pairs = scene_.spec.mps.gradient_correction == GradientCorrection::MomentMatrixPairs;
    const bool normal = scene_.spec.mps.normal_wall_pairs;
    warnings_.push_back(fmt::format(
        "numerics.gradient_correction = \"{}\"{} is validated {}: in the 3D hydrostatic box {} "
        "(docs/validation.md)",
        gradient_correction_name(scene_.spec.mps.gradient_correction), normal ? " with wall_pairs = \"normal\"" : "",
        normal ? "in 3D on the standing wave only (cases/standing_wave/tank_3d.toml)" : "in 2D only",
        normal ? "the pressure profile is 3.8 % off (3 % by default) and the walls take 2.6 % (side) and 5.1 % "
                 "(all, vertically) more than the water's weight"
        : pairs ? "the pressure profile is 3.9 % off (3 % by default) and the side walls take 1.5 % too little"
                : "it leaves the floor pressure 3.5 % low and the pressure profile 11 % off"));
  }
  const double re = scene_.spec.mps.re_density;
  if (scene_.spec.mps.arrangement == FluidArrangement::Fcc && (re < 1.95 - 1e-9 || re > 2.15 + 1e-9)) {
    // zone_scan in tools/lattice_shear_stability.py: no growing shear mode of the fcc lattice for
    // re_density 1.95-2.15 l0; outside it stability comes and goes as shells cross re (+0.09 at 2.4).
    warnings_.push_back(fmt::format(
        "numerics.initial_arrangement = \"fcc\" with re_density = {:g} l0: the fcc lattice is checked free of "
        "growing shear modes only for re_density 1.95-2.15 l0 (the default 2.1); at other radii it may buckle as "
        "the cubic one does (tools/lattice_shear_stability.py, zone_scan, gives the growth rate)",
        re));
  }
  for (const auto& b : scene_.spec.bodies) {
    if (b.release_time >= scene_.spec.time.end) {
      warnings_.push_back(fmt::format("body '{}' is held for the whole run (release_time {} s, time.end {} s)", b.name,
                                      b.release_time, scene_.spec.time.end));
    }
  }
  // NUMERICS trap 3: the DEM step must resolve the contact period of a whole body pressed on with
  // all its DEM particles at once (at least 20 steps per period).
  const auto& dem = scene_.dem;
  for (std::size_t b = 0; b < scene_.bodies.size(); ++b) {
    double k_max = 0.0;
    for (const auto& sp : dem.spheres()) {
      if (sp.body != b) continue;
      for (const auto& pn : dem.panels()) {
        if (pn.body == static_cast<std::int32_t>(b)) continue;  // its own faces
        if (dem.has_pair(sp.material, pn.material)) k_max = std::max(k_max, dem.parameters(sp.material, pn.material).stiffness);
      }
    }
    const std::size_t n = scene_.dem_particles(b);
    if (n == 0 || k_max == 0.0) continue;
    const double period = 2.0 * M_PI / std::sqrt(n * k_max / scene_.bodies[b].mass);
    const double per_period = period / scene_.spec.dem.dt;
    if (per_period < 20.0) {
      warnings_.push_back(fmt::format(
          "body '{}': the DEM step {:.2e} s gives {:.1f} steps per contact period ({:.2e} s with all {} DEM "
          "particles in contact, k = {:.3g} N/m); at least 20 are needed: lower dem.dt",
          scene_.bodies[b].name, scene_.spec.dem.dt, per_period, period, n, k_max));
    }
  }
}

template <int D>
void Simulation<D>::warn_about_gamma() {
  // With gamma_speed the weight of eq. 8's density term grows as dt^2: at the largest step it may
  // exceed the range the mixed source is used in (0.01-0.1), where the density correction moves a
  // squeezed particle by a large part of l0 in one step (seen: fluid pushed into a slide's wall
  // layer at gamma 0.25).
  const auto& m = scene_.spec.mps;
  const auto& ts = scene_.spec.time;
  const double dt = ts.adaptive ? ts.dt_max : ts.dt;
  const double g = m.gamma_at(dt);
  if (m.gamma_speed > 0.0 && g > kGammaAdvisory) {
    warnings_.push_back(fmt::format(
        "numerics.gamma_speed = {:g} m/s gives gamma = {:.3g} at the step {:.2e} s (above {:g}); a step of at "
        "most {:.2e} s keeps it below",
        m.gamma_speed, g, dt, kGammaAdvisory, std::sqrt(kGammaAdvisory / m.gamma) * m.spacing / m.gamma_speed));
  }
}

template <int D>
bool Simulation<D>::finished() const {
  const auto& t = scene_.spec.time;
  return time_ >= t.end - 1e-9 * std::max(t.end, 1.0) - (t.adaptive ? 0.0 : 0.5 * t.dt);
}

template <int D>
double Simulation<D>::next_dt() const {
  const auto& ts = scene_.spec.time;
  if (!ts.adaptive) return ts.dt;
  const auto& ps = scene_.particles;
  double vmax2 = 0.0;
  const std::size_t n = ps.size();
  const std::size_t first = scene_.bodies.empty() ? ps.fluid_begin : scene_.bodies.front().begin;
#pragma omp parallel for reduction(max : vmax2) schedule(static)
  for (std::size_t i = first; i < n; ++i) vmax2 = std::max(vmax2, ps.v[i].squaredNorm());
  const double l0 = scene_.spec.mps.spacing;
  double dt = ts.dt_max;
  if (vmax2 > 0.0) dt = std::min(dt, ts.cfl * l0 / std::sqrt(vmax2));
  if (scene_.spec.mps.viscosity > 0.0) dt = std::min(dt, 0.125 * l0 * l0 / scene_.spec.mps.viscosity);
  const double left = ts.end - time_;
  if (left > 0.0 && dt > left) dt = left;
  if (ts.dt_min > 0.0 && dt < ts.dt_min && left > ts.dt_min) {
    throw SimulationFault("dt_below_minimum",
                          fmt::format("time step {:.3e} s fell below time.dt_min = {:.3e} s (fastest particle "
                                      "{:.3g} m/s)",
                                      dt, ts.dt_min, std::sqrt(vmax2)));
  }
  return dt;
}

template <int D>
void Simulation<D>::step_bodies(double dt) {
  auto& ps = scene_.particles;
  auto& bodies = scene_.bodies;
  const auto& spec = scene_.spec;
  const std::size_t nb = bodies.size();
  const auto pressure = pressure_loads(ps, bodies);
  const auto viscous = ps.fluid_begin == ps.size()
                           ? std::vector<Wrench<D>>(nb)
                           : viscous_loads(ps, search_.within(ps.x, spec.mps.w_laplacian.re), bodies, spec.mps);
  // The explicit coupling of a body with the incompressible fluid is unstable (a step-to-step sign
  // flip of the load) when the fluid's added mass exceeds the body's. The bodies move with the
  // fluid load relaxed as F_used += w (F - F_used), w = M / (M + C rho_f V): exactly the scheme
  // with an artificial added mass C rho_f V, stable for any true added mass below M + 2 C rho_f V,
  // and with the same steady state; it only lags load changes by about C rho_f V / M steps.
  relaxed_fluid_.resize(nb);
  std::vector<Wrench<D>> held(nb);
  // A body before its release_time stays at rest (loads reported, pose and velocity kept).
  std::vector<std::uint8_t> waiting(nb, 0);
  for (std::size_t b = 0; b < nb; ++b) waiting[b] = time_ < spec.bodies[b].release_time - 1e-12;
  for (std::size_t b = 0; b < nb; ++b) {
    loads_[b] = BodyLoads<D>{};
    loads_[b].pressure = pressure[b];
    loads_[b].viscous = viscous[b];
    loads_[b].gravity.force = bodies[b].mass * spec.mps.gravity;
    Wrench<D> fluid = pressure[b];
    fluid += viscous[b];
    const double c = spec.bodies[b].added_mass_coefficient * spec.mps.density;
    const double w = bodies[b].mass / (bodies[b].mass + c * bodies[b].volume);
    auto& r = relaxed_fluid_[b];
    const bool launched = bodies[b].state.velocity.norm() > 0.0;
    if (waiting[b]) {
      r = fluid;  // held (at rest, as read_case requires): it is released with the load it carries
    } else if (first_body_step_) {
      // A body at rest starts with the fluid's load (buoyancy); one launched with a velocity starts
      // from none, so the launching impulse is shared with the fluid as by an added mass.
      r = launched ? Wrench<D>{} : fluid;
    }
    if (!waiting[b] && (!first_body_step_ || launched)) {
      r.force += w * (fluid.force - r.force);
      if constexpr (D == 2) {
        const double wr = bodies[b].inertia / (bodies[b].inertia + c * bodies[b].volume_inertia);
        r.moment += wr * (fluid.moment - r.moment);
      } else {
        const double wr = bodies[b].inertia.trace() / (bodies[b].inertia.trace() + c * bodies[b].volume_inertia.trace());
        r.moment += wr * (fluid.moment - r.moment);
      }
    }
    held[b] = r;
    held[b] += loads_[b].gravity;
    dem_stats_[b] = DemStats{};
  }
  first_body_step_ = false;
  // A body moves by its loads, or to its prescribed pose at time t (its loads then only reported).
  const auto move = [&](std::size_t b, const Wrench<D>& w, double h, double t) {
    if (waiting[b]) return;
    const auto& m = spec.bodies[b].motion;
    if (!m.prescribed()) {
      bodies[b].integrate(w, h);
      return;
    }
    const double since = t - spec.bodies[b].release_time;
    bodies[b].state.position = motion_origin_[b] + m.displacement(since) * m.direction;
    bodies[b].state.velocity = m.speed(since) * m.direction;
  };
  // The body's mean velocity over the step (its displacement over dt), summed after each move.
  std::vector<Vec<D>> mean_velocity(nb, Vec<D>::Zero());
  std::vector<Angular<D>> mean_omega(nb, zero_angular<D>());
  const auto add_to_mean = [&](std::size_t b, double weight) {
    mean_velocity[b] += weight * bodies[b].state.velocity;
    mean_omega[b] += weight * bodies[b].state.omega;
  };
  auto& dem = scene_.dem;
  if (dem.empty()) {
    for (std::size_t b = 0; b < nb; ++b) {
      move(b, held[b], dt, time_ + dt);
      add_to_mean(b, 1.0);
    }
  } else {
    const int n = std::max(1, static_cast<int>(std::ceil(dt / spec.dem.dt - 1e-9)));
    const double h = dt / n;
    // Candidate pairs for this step: reach = the farthest a DEM particle can move in dt.
    double reach = 0.0;
    for (std::size_t bi = 0; bi < nb; ++bi) {
      const auto& b = bodies[bi];
      double rmax = 0.0;
      for (const auto& q : b.local_x) rmax = std::max(rmax, q.norm());
      double w = 0.0;
      if constexpr (D == 2) {
        w = std::abs(b.state.omega);
      } else {
        w = b.state.omega.norm();
      }
      const double accel = held[bi].force.norm() / b.mass + 10.0 * spec.mps.gravity.norm();
      reach = std::max(reach, (b.state.velocity.norm() + w * rmax) * dt + accel * dt * dt);
    }
    dem.prepare(ps, bodies, 2.0 * reach + 0.05 * spec.mps.spacing);
    std::vector<Wrench<D>> fn, ft;
    std::vector<DemStats> st;
    for (int k = 0; k < n; ++k) {
      dem.forces(ps, bodies, h, fn, ft, st);
      for (std::size_t b = 0; b < nb; ++b) {
        Wrench<D> total = held[b];
        total += fn[b];
        total += ft[b];
        move(b, total, h, time_ + (k + 1) * h);
        add_to_mean(b, 1.0 / n);
        loads_[b].contact_normal.force += fn[b].force / n;
        loads_[b].contact_normal.moment += fn[b].moment / n;
        loads_[b].contact_tangential.force += ft[b].force / n;
        loads_[b].contact_tangential.moment += ft[b].moment / n;
        dem_stats_[b].contacts = std::max(dem_stats_[b].contacts, st[b].contacts);
        dem_stats_[b].body_contacts = std::max(dem_stats_[b].body_contacts, st[b].body_contacts);
        dem_stats_[b].max_overlap = std::max(dem_stats_[b].max_overlap, st[b].max_overlap);
      }
    }
  }
  // The fluid's next step sees each body's wall moving with its mean velocity over this step, the
  // motion that carried the wall: at a contact the velocity at the last DEM sub-step rings at the
  // contact spring's frequency (a block resting on the floor, still to 1e-7 m, reaches 1e-5 m/s),
  // and the projection answers that ringing with a pressure load that does not average out (the
  // block's 8 % too light on the floor; docs/validation.md).
  for (std::size_t b = 0; b < nb; ++b) bodies[b].place_particles(ps, mean_velocity[b], mean_omega[b]);
}

// The fluid particles in the order of the neighbour search's cells (a row of cells along x is one
// run of memory), so that the neighbours every operator and the PPE's rows touch lie close in
// memory; the flow scatters the lattice's initial order. The solids keep their places (layout
// contract); the neighbour list and the AMG hierarchy, both in particle indices, are rebuilt.
template <int D>
void Simulation<D>::sort_fluid_by_cell() {
  auto& ps = scene_.particles;
  search_.update(ps.x);
  std::vector<std::size_t> order(ps.size());
  std::iota(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(ps.fluid_begin), std::size_t{0});
  std::size_t k = ps.fluid_begin;
  for (std::uint32_t j : search_.cell_order()) {
    if (j >= ps.fluid_begin) order[k++] = j;
  }
  ps.permute(order);
  search_.update(ps.x, true);
  fluid_.refresh_solver_setup();
}

template <int D>
StepReport Simulation<D>::advance(double dt) {
  StepReport r;
  r.dt = dt;
  // On a schedule of the step number, as the hierarchy's rebuilds, so that a resumed run sorts
  // where the original did.
  const std::size_t sort_every = scene_.spec.sort_interval;
  if (sort_every > 0 && step_ % sort_every == 0) {
    auto t = timer_.scope(Phase::Neighbors);
    sort_fluid_by_cell();
  }
  // The AMG hierarchy is rebuilt on steps that are multiples of amg_reuse: a schedule of the step
  // number alone, so checkpoints (taken at such steps) resume bitwise.
  if (step_ % static_cast<std::size_t>(scene_.spec.mps.amg_reuse) == 0) fluid_.refresh_solver_setup();
  // A dry case (bodies and walls only) has no fluid to step: its solids carry no fluid load.
  const bool dry = scene_.particles.fluid_begin == scene_.particles.size();
  if (!dry) r.fluid = fluid_.step(scene_.particles, search_, dt, timer_);
  wall_corrections_ += r.fluid.wall_corrections;
  const auto& by_solid = r.fluid.wall_corrections_by_solid;
  for (std::size_t s = 0; s < by_solid.size() && s < wall_corrections_by_solid_.size(); ++s) {
    wall_corrections_by_solid_[s] += by_solid[s];
  }
  damp_fluid_velocities(scene_.particles, settling_factor(scene_.spec.time, time_, dt));
  if (!scene_.bodies.empty()) {
    auto t = timer_.scope(Phase::Bodies);
    step_bodies(dt);
    r.dem_substeps = scene_.dem.empty() ? 0 : std::max(1, static_cast<int>(std::ceil(dt / scene_.spec.dem.dt - 1e-9)));
  }
  ++step_;
  time_ = scene_.spec.time.adaptive ? time_ + dt : static_cast<double>(step_) * dt;
  return r;
}

template <int D>
std::size_t Simulation<D>::remove_escaped_fluid() {
  if (!scene_.spec.remove_escaped_fluid) return 0;
  auto& ps = scene_.particles;
  std::vector<std::uint8_t> keep(ps.size(), 1);
  std::size_t gone = 0;
  for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
    if (outside_domain(ps.x[i])) {
      keep[i] = 0;
      ++gone;
    }
  }
  if (gone > 0) ps.compact(keep);  // the neighbour search rebuilds on the size change
  removed_fluid_ += gone;
  return gone;
}

template <int D>
void Simulation<D>::check_state() const {
  const auto& ps = scene_.particles;
  const std::size_t n = ps.size();
  std::size_t bad = n;
#pragma omp parallel for reduction(min : bad) schedule(static)
  for (std::size_t i = ps.fluid_begin; i < n; ++i) {
    if (!ps.x[i].allFinite() || !ps.v[i].allFinite() || !std::isfinite(ps.p[i])) bad = std::min(bad, i);
  }
  if (bad < n) {
    throw SimulationFault("not_finite",
                          fmt::format("non-finite value on fluid particle {} (position ({}), velocity ({}), "
                                      "pressure {})",
                                      bad, fmt::join(ps.x[bad], ", "), fmt::join(ps.v[bad], ", "), ps.p[bad]));
  }
  const double overlap_limit = scene_.spec.dem.overlap_limit * scene_.spec.dem.radius * scene_.spec.mps.spacing;
  for (std::size_t k = 0; k < scene_.bodies.size(); ++k) {
    const auto& b = scene_.bodies[k];
    if (!b.state.position.allFinite() || !b.state.velocity.allFinite()) {
      throw SimulationFault("not_finite", fmt::format("non-finite state of body '{}'", b.name));
    }
    if (dem_stats_[k].max_overlap > overlap_limit) {
      throw SimulationFault(
          "body_through_wall",
          fmt::format("body '{}' (centre of mass at ({})) overlaps a wall or body by {:.3e} m, more than "
                      "dem.overlap_limit = {} DEM radii ({:.3e} m): it is passing through (contact too soft "
                      "or DEM step too long)",
                      b.name, fmt::join(b.state.position, ", "), dem_stats_[k].max_overlap,
                      scene_.spec.dem.overlap_limit, overlap_limit));
    }
  }
  std::size_t out = n;
#pragma omp parallel for reduction(min : out) schedule(static)
  for (std::size_t i = ps.fluid_begin; i < n; ++i) {
    if (outside_domain(ps.x[i])) {
      out = std::min(out, i);
    }
  }
  if (out < n) {
    throw SimulationFault("particle_left_domain",
                          fmt::format("fluid particle {} left the domain: position ({}) outside [({}), ({})]",
                                      out, fmt::join(ps.x[out], ", "), fmt::join(domain_lo_, ", "),
                                      fmt::join(domain_hi_, ", ")));
  }
}

template class Simulation<2>;
template class Simulation<3>;

}  // namespace mpsdem
