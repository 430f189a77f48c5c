// The paper's two cases at a coarse spacing (l0 = 0.02 m, CFL-limited fluid step, DEM step of
// Table 2): the wedge slides to the floor and stops there, it never sinks into the ramp, and no
// water passes through the ramp or the wedge.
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
  double max_overlap = 0.0;     // deepest DEM overlap over the run [m]
  std::size_t below_ramp = 0;   // fluid particles found more than l0/2 behind the ramp or floor
  std::size_t inside_slide = 0; // fluid particles found more than l0/2 inside the wedge
  std::size_t fluid_start = 0, fluid_end = 0;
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

SlideOutcome run_heinrich(const std::string& name, double t_end) {
  auto sim = testing::load_simulation<2>(
      name, {"numerics.spacing=0.02", "time.dt=", "time.cfl=0.2", "time.dt_max=5e-4",
             "output.interval=1.0", "time.end=" + std::to_string(t_end)});
  const auto initial = sim.spec().bodies[0].polygon;
  const Vec<2> com0 = sim.bodies()[0].state.position;
  const double low0 = lowest(initial);
  SlideOutcome out;
  out.fluid_start = sim.particles().size() - sim.particles().fluid_begin;
  double next_check = 0.0;
  testing::run_until(sim, t_end, [&](const Simulation<2>& s) {
    out.max_overlap = std::max(out.max_overlap, s.dem_stats()[0].max_overlap);
    if (s.time() < next_check) return;
    next_check += 0.05;
    const auto& ps = s.particles();
    const auto wedge = outline(s.bodies()[0], initial, com0);
    for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
      const Vec<2>& x = ps.x[i];
      // The ramp is x + y = 1 for x < 1, the floor y = 0 beyond.
      const double behind = x.x() < 1.0 ? (1.0 - x.x() - x.y()) / std::sqrt(2.0) : -x.y();
      out.below_ramp += behind > 0.5 * kSpacing;
      out.inside_slide += point_in_polygon(wedge, x, 0.0) && [&] {
        double d = 1e9;
        for (std::size_t k = 0, j = wedge.size() - 1; k < wedge.size(); j = k++) {
          d = std::min(d, distance_to_segment(x, wedge[j], wedge[k]));
        }
        return d > 0.5 * kSpacing;
      }();
    }
  });
  out.corner_drop = low0 - lowest(outline(sim.bodies()[0], initial, com0));
  out.final_speed = sim.bodies()[0].state.velocity.norm();
  out.fluid_end = sim.particles().size() - sim.particles().fluid_begin;
  std::printf("%s at l0 = %.2f m: lowest corner dropped %.4f m, final speed %.2e m/s, deepest overlap %.2e m "
              "(%.3f l0), fluid behind the ramp %zu, inside the wedge %zu, fluid particles %zu -> %zu\n",
              name.c_str(), kSpacing, out.corner_drop, out.final_speed, out.max_overlap,
              out.max_overlap / kSpacing, out.below_ramp, out.inside_slide, out.fluid_start, out.fluid_end);
  return out;
}

void expect_landed(const std::string& name, const SlideOutcome& o, double drop) {
  const auto tol = [&](const char* key) { return testing::tolerance(name, key); };
  EXPECT_NEAR(o.corner_drop, drop, tol("corner_drop") * kSpacing);  // lowest corner on the floor
  EXPECT_LT(o.final_speed, tol("final_speed"));                     // stopped
  EXPECT_LT(o.max_overlap, tol("overlap") * kSpacing);              // never sinks into the ramp
  EXPECT_EQ(o.below_ramp, 0u);
  EXPECT_EQ(o.inside_slide, 0u);
  EXPECT_EQ(o.fluid_start, o.fluid_end);
}

// Times after the release at 0.2 s (the case's bodies[0].release_time).
// Submerged: reaches the floor at about 1.2 s (drop 0.49 m), rocks on it and is at rest by 1.7 s.
TEST(Heinrich, SubmarineCoarseLandsOnTheFloor) { expect_landed("heinrich_submarine", run_heinrich("heinrich_submarine", 2.2), 0.49); }

// Subaerial: enters the water at the surface and reaches the floor at about 0.52 s (drop 0.40 m);
// its front corner strikes the floor first and the wedge bounces on it for some 0.5 s, so it is
// judged at rest 1.3 s after the release (at 1.0 s it was still rocking at 1.4 cm/s in a run that
// differed from another only by round-off; at rest from 1.03 s in that one).
TEST(Heinrich, SubaerialCoarseLandsOnTheFloor) { expect_landed("heinrich_subaerial", run_heinrich("heinrich_subaerial", 1.5), 0.40); }

}  // namespace
}  // namespace mpsdem
