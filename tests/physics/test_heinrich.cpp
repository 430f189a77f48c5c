// The paper's two cases at a coarse spacing (l0 = 0.02 m, CFL-limited fluid step, DEM step of
// Table 2): the wedge slides to the floor and stops there, it never sinks into the ramp, and no
// water passes through the ramp or the wedge. And two wedges on the same ramp (cases/two_slides).
#include <gtest/gtest.h>

#include <cmath>

#include "mpsdem/geometry/polygon.hpp"
#include "support/reference.hpp"
#include "support/run_case.hpp"

namespace mpsdem {
namespace {

constexpr double kSpacing = 0.02;

struct SlideOutcome {
  double corner_drop = 0.0;     // drop of the wedge's lowest corner [m]
  double final_speed = 0.0;     // of the centre of mass [m/s]
  double max_overlap = 0.0;     // deepest DEM overlap over the run, with walls or other bodies [m]
  std::size_t inside_slide = 0; // fluid particles found more than l0/2 inside the wedge
  double first_body_contact = -1.0;  // time of the first contact with another body [s]; -1: none
  std::size_t dry_front = 0;    // front-face wall particles under water with no fluid within 1.5 l0
                                // (particle-checks while sliding: the paper's detachment, Fig. 5)
};

struct RunOutcome {
  std::vector<SlideOutcome> slides;  // one per body
  std::size_t below_ramp = 0;        // fluid particles found more than l0/2 behind the ramp or floor
  std::size_t fluid_start = 0, fluid_end = 0;
  std::size_t wall_corrections = 0;  // fluid particles the wall guard put back (mps/wall_guard.hpp)
  double particle_steps = 0.0;       // fluid particles x steps
  // The largest of the wedges' kinetic energy (translation and rotation) less the work their
  // submerged weight has done, (m - rho V) g times the drop of the centre of mass, over the run [J]:
  // water and contact only take energy away, so a submerged slide keeps this <= 0 (the settled
  // water's noise aside). Not a bound for a slide in air (its full weight works there).
  double energy_excess = -1e300;
  double released = 0.0;             // the largest work of the submerged weights [J]
};

// The wedge's outline at the body's current pose.
std::vector<Vec<2>> outline(const RigidBody<2>& body, const std::vector<Vec<2>>& initial, const Vec<2>& com0) {
  std::vector<Vec<2>> out;
  for (const auto& c : initial) out.push_back(body.state.position + body.rotation() * (c - com0));
  return out;
}

double lowest(const std::vector<Vec<2>>& poly) {
  double y = 1e9;
  for (const auto& c : poly) y = std::min(y, c.y());
  return y;
}

// Whether x lies inside the polygon by more than l0/2.
bool deep_inside(const std::vector<Vec<2>>& poly, const Vec<2>& x) {
  if (!point_in_polygon(poly, x, 0.0)) return false;
  double d = 1e9;
  for (std::size_t k = 0, j = poly.size() - 1; k < poly.size(); j = k++) d = std::min(d, distance_to_segment(x, poly[j], poly[k]));
  return d > 0.5 * kSpacing;
}

// Wall particles of the body's vertical downslope face (normal along +x) that lie more than 1.5 l0
// under the still-water level and above the floor, with no fluid particle within 1.5 l0: the
// paper sees the water detach from that face at t = 1.0 s (its Fig. 5, put down to negative
// pressures being clamped). The wedge's faces on the ramp or against another body are dry by design
// and not looked at; the face's foot on the floor neither.
std::size_t dry_front_face(const ParticleSet<2>& ps, std::int32_t body, double water_level) {
  const double reach = 1.5 * kSpacing;
  std::size_t dry = 0;
  for (std::size_t i = 0; i < ps.fluid_begin; ++i) {
    if (ps.body[i] != body || ps.kind[i] != Kind::Wall || ps.normal[i].x() < 0.9) continue;
    if (ps.x[i].y() > water_level - reach || ps.x[i].y() < reach) continue;
    bool wet = false;
    for (std::size_t j = ps.fluid_begin; j < ps.size() && !wet; ++j) wet = (ps.x[j] - ps.x[i]).norm() <= reach;
    dry += !wet;
  }
  return dry;
}

// Runs a case on the Heinrich ramp (x + y = 1 for x < 1, the floor y = 0 beyond) with one or more
// wedges, checking for leaks every 0.05 s, and for water detached from the wedges' front faces
// every 0.05 s from 0.05 s after the release until they stop.
RunOutcome run_slides(const std::string& name, double t_end) {
  auto sim = testing::load_simulation<2>(
      name, {"numerics.spacing=0.02", "time.dt=", "time.cfl=0.2", "time.dt_max=5e-4",
             "output.interval=1.0", "time.end=" + std::to_string(t_end)});
  const std::size_t nb = sim.bodies().size();
  std::vector<std::vector<Vec<2>>> initial(nb);
  std::vector<Vec<2>> com0(nb);
  RunOutcome out;
  out.slides.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) initial[b] = sim.spec().bodies[b].polygon, com0[b] = sim.bodies()[b].state.position;
  out.fluid_start = sim.particles().size() - sim.particles().fluid_begin;
  double water_level = -1e9;  // the still water's top (the fluid regions are filled to it)
  for (std::size_t i = sim.particles().fluid_begin; i < sim.particles().size(); ++i)
    water_level = std::max(water_level, sim.particles().x[i].y() + 0.5 * kSpacing);
  double next_check = 0.0;
  const double rho = sim.spec().mps.density, g = sim.spec().mps.gravity.norm();
  testing::run_until(sim, t_end, [&](const Simulation<2>& s) {
    double kinetic = 0.0, work = 0.0;
    for (std::size_t b = 0; b < nb; ++b) {
      const auto& body = s.bodies()[b];
      kinetic += 0.5 * body.mass * body.state.velocity.squaredNorm() + 0.5 * body.inertia * body.state.omega * body.state.omega;
      work += (body.mass - rho * body.volume) * g * (com0[b].y() - body.state.position.y());
    }
    out.energy_excess = std::max(out.energy_excess, kinetic - work);
    out.released = std::max(out.released, work);
    for (std::size_t b = 0; b < nb; ++b) {
      auto& o = out.slides[b];
      o.max_overlap = std::max(o.max_overlap, s.dem_stats()[b].max_overlap);
      if (o.first_body_contact < 0.0 && s.dem_stats()[b].body_contacts > 0) o.first_body_contact = s.time();
    }
    if (s.time() < next_check) return;
    next_check += 0.05;
    const auto& ps = s.particles();
    std::vector<std::vector<Vec<2>>> wedges(nb);
    for (std::size_t b = 0; b < nb; ++b) wedges[b] = outline(s.bodies()[b], initial[b], com0[b]);
    for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
      const Vec<2>& x = ps.x[i];
      const double behind = x.x() < 1.0 ? (1.0 - x.x() - x.y()) / std::sqrt(2.0) : -x.y();
      out.below_ramp += behind > 0.5 * kSpacing;
      for (std::size_t b = 0; b < nb; ++b) out.slides[b].inside_slide += deep_inside(wedges[b], x);
    }
    for (std::size_t b = 0; b < nb; ++b) {
      const auto& body = s.bodies()[b];
      if (s.time() >= s.spec().bodies[b].release_time + 0.05 && body.state.velocity.norm() > 0.05)
        out.slides[b].dry_front += dry_front_face(ps, static_cast<std::int32_t>(b), water_level);
    }
  });
  for (std::size_t b = 0; b < nb; ++b) {
    auto& o = out.slides[b];
    o.corner_drop = lowest(initial[b]) - lowest(outline(sim.bodies()[b], initial[b], com0[b]));
    o.final_speed = sim.bodies()[b].state.velocity.norm();
    std::printf("%s at l0 = %.2f m, body '%s': lowest corner dropped %.4f m (now at y = %.4f m), final speed %.2e m/s, "
                "deepest overlap %.2e m (%.3f l0), fluid inside the wedge %zu, first contact with another body %s, "
                "front-face particles without water within 1.5 l0 while sliding %zu\n",
                name.c_str(), kSpacing, sim.bodies()[b].name.c_str(), o.corner_drop, lowest(initial[b]) - o.corner_drop,
                o.final_speed, o.max_overlap, o.max_overlap / kSpacing, o.inside_slide,
                o.first_body_contact < 0.0 ? "none" : (std::to_string(o.first_body_contact) + " s").c_str(),
                o.dry_front);
  }
  out.fluid_end = sim.particles().size() - sim.particles().fluid_begin;
  out.wall_corrections = sim.wall_corrections();
  out.particle_steps = static_cast<double>(out.fluid_end) * static_cast<double>(sim.step_count());
  std::printf("%s: fluid behind the ramp %zu, fluid particles %zu -> %zu, put back by the wall guard %zu (in %.2e particle-steps); "
              "kinetic energy less the submerged weights' work at most %.3f J (the work up to %.1f J)\n",
              name.c_str(), out.below_ramp, out.fluid_start, out.fluid_end, out.wall_corrections, out.particle_steps,
              out.energy_excess, out.released);
  return out;
}

// The wall guard keeps fluid out of the ramp by construction; that it rarely has to is the check
// of the pressure's wall condition (measured 2026-12-18: once in 3.7e7 particle-steps on the
// submarine case, once in 9.6e6 on the subaerial one, never on two_slides).
void expect_few_wall_corrections(const RunOutcome& r) {
  EXPECT_LT(static_cast<double>(r.wall_corrections), 1e-5 * r.particle_steps);
}

void expect_landed(const std::string& name, const RunOutcome& r, double drop) {
  const auto tol = [&](const char* key) { return testing::tolerance(name, key); };
  const auto& o = r.slides[0];
  EXPECT_NEAR(o.corner_drop, drop, tol("corner_drop") * kSpacing);  // lowest corner on the floor
  EXPECT_LT(o.final_speed, tol("final_speed"));                     // stopped
  EXPECT_LT(o.max_overlap, tol("overlap") * kSpacing);              // never sinks into the ramp
  EXPECT_EQ(r.below_ramp, 0u);
  EXPECT_EQ(o.inside_slide, 0u);
  EXPECT_EQ(r.fluid_start, r.fluid_end);
  expect_few_wall_corrections(r);
}

// The wedge is drawn on the ramp: at l0 = 0.01 m lattice nodes lie on that contact line, 0.52 l0
// from a ramp particle and 0.54 l0 from a wedge particle, beyond the 0.5 l0 clearance. One such
// particle ended inside the wedge at 23 kPa for the whole paper-resolution run; the placement
// must leave no fluid nearer than l0 to two solids (docs/theory.md, "Geometry convention").
TEST(Heinrich, NoFluidPlacedBetweenTheWedgeAndTheRamp) {
  for (const char* spacing : {"numerics.spacing=0.01", "numerics.spacing=0.02"}) {
    auto sim = testing::load_simulation<2>("heinrich_submarine", {spacing});
    const auto& ps = sim.particles();
    const double l0 = sim.spec().mps.spacing;
    std::size_t squeezed = 0;
    for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
      double to_wall = 1e9, to_body = 1e9;
      for (std::size_t j = 0; j < ps.fluid_begin; ++j) {
        const double d = (ps.x[j] - ps.x[i]).norm();
        (ps.body[j] == kNoBody ? to_wall : to_body) = std::min(ps.body[j] == kNoBody ? to_wall : to_body, d);
      }
      squeezed += to_wall < (1.0 - 1e-6) * l0 && to_body < (1.0 - 1e-6) * l0;
    }
    std::printf("%s: %zu fluid particles, %zu nearer than l0 to both the ramp and the wedge\n", spacing,
                ps.size() - ps.fluid_begin, squeezed);
    EXPECT_EQ(squeezed, 0u);
  }
}

// Times after the release at 0.2 s (the case's bodies[0].release_time).
// Submerged: reaches the floor at about 1.2 s (drop 0.49 m), rocks on it and is at rest by 1.7 s.
// The water stays on its vertical front face all the way down (the paper's Fig. 5 shows it
// detached at 1.0 s after the release and puts it down to clamped negative pressures; here the
// negative pressures are clamped too).
TEST(Heinrich, SubmarineCoarseLandsOnTheFloor) {
  const auto r = run_slides("heinrich_submarine", 2.2);
  expect_landed("heinrich_submarine", r, 0.49);
  EXPECT_EQ(r.slides[0].dry_front, 0u);
}

// Subaerial: enters the water at the surface and reaches the floor at about 0.52 s (drop 0.40 m);
// its front corner strikes the floor first and the wedge bounces on it for some 0.5 s, so it is
// judged at rest 1.3 s after the release (at 1.0 s it was still rocking at 1.4 cm/s in a run that
// differed from another only by round-off; at rest from 1.03 s in that one). Its front face enters
// the water with air beside it (8 dry particle-checks, 2026-12-18), so that is not checked.
TEST(Heinrich, SubaerialCoarseLandsOnTheFloor) { expect_landed("heinrich_subaerial", run_slides("heinrich_subaerial", 1.5), 0.40); }

// Several slides at once: the rear wedge (mu 0.27) catches the front one (mu 0.5) on the ramp and
// pushes it; neither passes into the other or into the ramp, no water into either, and the contact
// between them makes no energy; the front one reaches the floor. Neither one's rest at the end is
// asserted: the rear one comes to rest on the slope against the front one, or climbs onto its top
// and tumbles over it, knocking it into motion again. In 4 of 16 runs that differed only in dt_max
// (4e-4 to 6e-4 s, two builds, 2026-12-22) it tumbled, and in one of them the front one was moving
// at 2.0 s; since the moving walls are predicted in n* (2026-12-23) the front one was still moving
// at 2.0 s in 3 of 5 such runs (0.02-0.23 m/s; at 3.0 s in 2 of 4). That outcome is chaotic, not a
// fault: the energy bound held in all of them.
TEST(TwoSlides, RearCatchesTheFrontWithoutPassingIntoIt) {
  const auto r = run_slides("two_slides", 2.0);
  const auto tol = [](const char* key) { return testing::tolerance("two_slides", key); };
  const auto& front = r.slides[0];
  const auto& rear = r.slides[1];
  ASSERT_GE(rear.first_body_contact, 0.0);
  EXPECT_LT(rear.first_body_contact, 0.9);  // on the ramp: the front one reaches the floor at about 0.97 s
  EXPECT_EQ(front.first_body_contact, rear.first_body_contact);
  EXPECT_NEAR(front.corner_drop, 0.24, tol("corner_drop") * kSpacing);
  EXPECT_LT(r.energy_excess, tol("energy_excess") * r.released);
  for (const auto& o : r.slides) {
    EXPECT_LT(o.max_overlap, tol("overlap") * kSpacing);
    EXPECT_EQ(o.inside_slide, 0u);
    EXPECT_EQ(o.dry_front, 0u);
  }
  EXPECT_EQ(r.below_ramp, 0u);
  EXPECT_EQ(r.fluid_start, r.fluid_end);
  expect_few_wall_corrections(r);
}

}  // namespace
}  // namespace mpsdem
