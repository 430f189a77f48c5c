// Still water in a tank (2D and 3D): pressure against rho g (H - y) after settling.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mpsdem/probes/probes.hpp"
#include "support/reference.hpp"
#include "support/run_case.hpp"

namespace mpsdem {
namespace {

template <int D>
struct HydrostaticResult {
  double floor_ratio = 0.0;     // mean floor wall pressure / (rho g (H + l0/2)) (they sit l0/2 below the floor)
  double profile_l2 = 0.0;      // relative L2 error of the layer-averaged pressure profile, last quarter
  double particle_l2 = 0.0;     // the same per particle (includes particle-scale noise)
  double noise = 0.0;           // std of the floor pressure over the last quarter / (rho g H)
  // The deepest a fluid particle's centre went past a drawn wall, in l0 (negative: none reached
  // one; the wall particles sit at +0.5).
  double penetration = -1.0;
  bool false_surface = false;   // a particle below the top two layers was flagged
  std::size_t wall_corrections = 0;  // fluid particles the wall guard had to put back (none in still water)
  std::size_t fluid_start = 0, fluid_end = 0;
  // The wall-force probe (probes/), mean over the last quarter: on the wall at x = 0 (its
  // particles with x <= 0) against rho g H^2 / 2 (times the width in 3D), and on the whole tank's
  // vertical against the water's weight.
  double side_force_ratio = 0.0;
  double total_force_ratio = 0.0;
};

// The tank is [0, w]^(D-1) x [0, ...] with water H deep.
template <int D>
HydrostaticResult<D> run_hydrostatic(const std::string& name, double width, double depth,
                                     const std::vector<std::string>& overrides) {
  auto sim = testing::load_simulation<D>(name, overrides);
  const auto& spec = sim.spec();
  const double l0 = spec.mps.spacing, rho = spec.mps.density, g = -spec.mps.gravity[D - 1];
  // Particles sit at cell centres: the water fills [0, H] (top row at H - l0/2), and the floor's
  // wall particles sit half a spacing below the floor, at y = -l0/2, where rho g (H + l0/2) is due.
  const double surface = depth;
  const double floor_y = -0.5 * l0;
  const double rgh = rho * g * (surface - floor_y);
  const double t_end = spec.time.end;
  HydrostaticResult<D> r;
  r.fluid_start = sim.particles().fluid_count();
  std::vector<double> floor_series;
  double err2 = 0.0, ref2 = 0.0;
  const int layers = static_cast<int>(std::ceil(depth / l0)) + 3;
  std::vector<double> layer_p(layers, 0.0), layer_y(layers, 0.0), layer_n(layers, 0.0);
  const std::pair<Vec<D>, Vec<D>> side{Vec<D>::Constant(-1.0), [] {
                                         Vec<D> v = Vec<D>::Constant(10.0);
                                         v[0] = 0.0;
                                         return v;
                                       }()};
  const WallForceProbe<D> side_wall(sim.scene(), 0, &side), tank(sim.scene(), 0, nullptr);
  double side_sum = 0.0, total_sum = 0.0;
  int force_samples = 0;
  testing::run_until(sim, t_end, [&](const Simulation<D>& s) {
    const auto& ps = s.particles();
    for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
      for (int d = 0; d < D - 1; ++d) {
        r.penetration = std::max({r.penetration, -ps.x[i][d] / l0, (ps.x[i][d] - width) / l0});
      }
      r.penetration = std::max(r.penetration, -ps.x[i][D - 1] / l0);
      if (ps.surface[i] && ps.x[i][D - 1] < depth - 3.0 * l0) r.false_surface = true;
    }
    if (s.time() < 0.75 * t_end) return;
    double sum = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < ps.fluid_begin; ++i) {
      if (ps.kind[i] != Kind::Wall || std::abs(ps.x[i][D - 1] - floor_y) > 1e-9) continue;
      bool middle = true;
      for (int d = 0; d < D - 1; ++d) middle = middle && ps.x[i][d] > 0.3 * width && ps.x[i][d] < 0.7 * width;
      if (!middle) continue;
      sum += ps.p[i];
      ++count;
    }
    floor_series.push_back(sum / count);
    side_sum += side_wall.force(ps)[0];
    total_sum += tank.force(ps)[D - 1];
    ++force_samples;
    for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
      const double exact = rho * g * (surface - ps.x[i][D - 1]);
      err2 += (ps.p[i] - exact) * (ps.p[i] - exact);
      ref2 += exact * exact;
      // Layer k sits at (k + 1/2) l0: floor() bins it whole (rounding would put the bin edges on
      // the layers and mix neighbouring ones at random).
      const int k = std::clamp(static_cast<int>(std::floor(ps.x[i][D - 1] / l0)), 0, layers - 1);
      layer_p[k] += ps.p[i];
      layer_y[k] += ps.x[i][D - 1];
      layer_n[k] += 1.0;
    }
  });
  double mean = 0.0;
  for (double v : floor_series) mean += v;
  mean /= floor_series.size();
  double var = 0.0;
  for (double v : floor_series) var += (v - mean) * (v - mean);
  r.floor_ratio = mean / rgh;
  r.noise = std::sqrt(var / floor_series.size()) / rgh;
  r.particle_l2 = std::sqrt(err2 / ref2);
  double perr2 = 0.0, pref2 = 0.0;
  for (int k = 0; k < layers; ++k) {
    if (layer_n[k] == 0.0) continue;
    const double exact = rho * g * (surface - layer_y[k] / layer_n[k]);
    perr2 += (layer_p[k] / layer_n[k] - exact) * (layer_p[k] / layer_n[k] - exact);
    pref2 += exact * exact;
  }
  r.profile_l2 = std::sqrt(perr2 / pref2);
  const double cross = std::pow(width, D - 2);  // the side wall's width in 3D
  const double weight = rho * g * spec.mps.particle_volume() * static_cast<double>(r.fluid_start);
  r.side_force_ratio = -(side_sum / force_samples) / (0.5 * rho * g * depth * depth * cross);
  r.total_force_ratio = -(total_sum / force_samples) / weight;
  r.fluid_end = sim.particles().fluid_count();
  r.wall_corrections = sim.wall_corrections();
  return r;
}

TEST(Hydrostatic, Tank2D) {
  const auto r = run_hydrostatic<2>("hydrostatic_2d", 0.5, 0.5, {});
  RecordProperty("floor_ratio", std::to_string(r.floor_ratio));
  RecordProperty("profile_l2", std::to_string(r.profile_l2));
  RecordProperty("noise", std::to_string(r.noise));
  std::printf("hydrostatic 2D: floor p / rho g H = %.4f, profile L2 = %.4f (per particle %.4f), floor noise = %.4f\n",
              r.floor_ratio, r.profile_l2, r.particle_l2, r.noise);
  EXPECT_NEAR(r.floor_ratio, 1.0, testing::tolerance("hydrostatic_2d", "floor_pressure"));
  EXPECT_LT(r.profile_l2, testing::tolerance("hydrostatic_2d", "profile"));
  std::printf("hydrostatic 2D: wall-force probe: side wall / (rho g H^2 / 2) = %.4f, tank's vertical / weight = %.4f\n",
              r.side_force_ratio, r.total_force_ratio);
  EXPECT_NEAR(r.side_force_ratio, 1.0, testing::tolerance("hydrostatic_2d", "side_wall_force"));
  EXPECT_NEAR(r.total_force_ratio, 1.0, testing::tolerance("hydrostatic_2d", "total_wall_force"));
  EXPECT_LT(r.penetration, 0.0);  // no centre on or past a wall
  EXPECT_FALSE(r.false_surface);
  EXPECT_EQ(r.fluid_start, r.fluid_end);
  EXPECT_EQ(r.wall_corrections, 0u);
}

TEST(Hydrostatic, Box3D) {
  const auto r = run_hydrostatic<3>("hydrostatic_3d", 0.1, 0.1, {});
  std::printf("hydrostatic 3D: floor p / rho g H = %.4f, profile L2 = %.4f (per particle %.4f), floor noise = %.4f\n",
              r.floor_ratio, r.profile_l2, r.particle_l2, r.noise);
  // The case puts the surface's pressure at the surface and weakens the density term's pull on
  // the under-filled layers below it (case.toml; docs/validation.md has the paper's settings too).
  EXPECT_NEAR(r.floor_ratio, 1.0, testing::tolerance("hydrostatic_3d", "floor_pressure"));
  EXPECT_LT(r.profile_l2, testing::tolerance("hydrostatic_3d", "profile"));
  std::printf("hydrostatic 3D: wall-force probe: side wall / (rho g H^2 w / 2) = %.4f, tank's vertical / weight = %.4f\n",
              r.side_force_ratio, r.total_force_ratio);
  EXPECT_NEAR(r.side_force_ratio, 1.0, testing::tolerance("hydrostatic_3d", "side_wall_force"));
  EXPECT_NEAR(r.total_force_ratio, 1.0, testing::tolerance("hydrostatic_3d", "total_wall_force"));
  std::printf("hydrostatic 3D: deepest centre past a wall %+.4f l0\n", r.penetration);
  EXPECT_LT(r.penetration, testing::tolerance("hydrostatic_3d", "wall_penetration"));
  EXPECT_FALSE(r.false_surface);
  EXPECT_EQ(r.fluid_start, r.fluid_end);
  EXPECT_EQ(r.wall_corrections, 0u);
}

}  // namespace
}  // namespace mpsdem
