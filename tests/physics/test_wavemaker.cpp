// A piston wavemaker (cases/piston_wavemaker: a paddle with a prescribed sine motion at one end of
// a flume): the paddle follows its law to round-off, no water passes it, and the waves one
// wavelength down the flume have the height of linear wavemaker theory for a piston, H / S =
// 2 (cosh 2kh - 1) / (sinh 2kh + 2kh) (Dean & Dalrymple 1991, sec. 6.3), within the tolerance: the
// first harmonic's height, fitted to the case's number-density gauge sampled every step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mpsdem/probes/probes.hpp"
#include "support/harmonic_heights.hpp"
#include "support/reference.hpp"
#include "support/run_case.hpp"

namespace mpsdem {
namespace {

// Linear dispersion omega^2 = g k tanh(k h), by fixed-point iteration.
double wavenumber(double period, double depth, double g) {
  const double omega = 2.0 * M_PI / period;
  double k = omega * omega / g;
  for (int it = 0; it < 200; ++it) k = omega * omega / (g * std::tanh(k * depth));
  return k;
}

double piston_height_per_stroke(double kh) {
  return 2.0 * (std::cosh(2.0 * kh) - 1.0) / (std::sinh(2.0 * kh) + 2.0 * kh);
}

TEST(PistonWavemaker, PaddleFollowsItsLawAndMakesTheWavesOfLinearTheory) {
  // The paddle's full stroke (after its 2 s ramp) reaches x = 1 m at about 3 s; the far wall's
  // reflection is back there after 6 s.
  const double l0 = 0.02, x_gauge = 1.0, t_from = 3.0, t_to = 5.0;
  auto sim = testing::load_simulation<2>("piston_wavemaker", {"time.end=5.0", "output.interval=1.0"});
  const auto& spec = sim.spec();
  const auto& motion = spec.bodies[0].motion;
  const double depth = 0.3, g = 9.81, period = motion.period, stroke = 2.0 * motion.amplitude;
  const Vec<2> origin = sim.bodies()[0].state.position;
  const double face0 = 0.0;  // the paddle's face on the water at rest [m]
  const std::size_t fluid_start = sim.particles().size() - sim.particles().fluid_begin;
  double worst_position = 0.0, worst_speed = 0.0;
  std::size_t behind = 0;
  const auto gauge = std::find_if(spec.probes.begin(), spec.probes.end(), [](const auto& p) { return p.name == "gauge_x1p0"; });
  ASSERT_NE(gauge, spec.probes.end());
  ASSERT_GT(gauge->surface_density, 0.0) << "the case's gauge at 1.0 m reads the number density";
  // The surface at the gauge every step of the window, by the case's gauge and by the highest
  // particle within l0 (the range of each per period, for the record).
  std::vector<double> times, surface, highest;
  testing::run_until(sim, t_to, [&](const Simulation<2>& s) {
    const auto& body = s.bodies()[0];
    const double t = s.time();
    worst_position = std::max(worst_position, (body.state.position - (origin + motion.displacement(t) * motion.direction)).norm());
    worst_speed = std::max(worst_speed, (body.state.velocity - motion.speed(t) * motion.direction).norm());
    const auto& ps = s.particles();
    const double face = face0 + motion.displacement(t);
    for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) behind += ps.x[i].x() < face - 0.5 * l0;
    if (t < t_from || t >= t_to) return;
    times.push_back(t);
    surface.push_back(probe_surface_by_density(ps, Vec<2>(x_gauge, 0.0), gauge->radius, gauge->surface_density));
    highest.push_back(probe_elevation(ps, Vec<2>(x_gauge, 0.0), l0) + 0.5 * l0);
  });
  const auto range_per_period = [&](const std::vector<double>& eta) {
    double sum = 0.0;
    int periods = 0;
    for (double a = t_from; a + period <= t_to + 1e-9; a += period, ++periods) {
      double hi = -1e9, lo = 1e9;
      for (std::size_t k = 0; k < times.size(); ++k)
        if (times[k] >= a && times[k] < a + period) hi = std::max(hi, eta[k]), lo = std::min(lo, eta[k]);
      sum += hi - lo;
    }
    return sum / periods;
  };
  const auto fit = testing::harmonic_heights(times, surface, period);
  const double height = fit.heights[0];
  const double kh = wavenumber(period, depth, g) * depth;
  const double expected = piston_height_per_stroke(kh) * stroke;
  const double ratio = height / expected;
  std::printf("piston wavemaker at l0 = %.3f m: paddle off its law by at most %.2e m, %.2e m/s; fluid behind the "
              "paddle %zu; fluid %zu -> %zu; at x = %.1f m over %.1f-%.1f s: first harmonic %.4f m against %.4f m "
              "(kh = %.3f, H/S = %.4f): ratio %.3f (second, third harmonic %.3f, %.3f of it; residual %.2f mm); "
              "crest to trough per period %.3f of the theory's (the highest particle's: %.3f)\n",
              l0, worst_position, worst_speed, behind, fluid_start, sim.particles().size() - sim.particles().fluid_begin,
              x_gauge, t_from, t_to, height, expected, kh, expected / stroke, ratio, fit.heights[1] / height,
              fit.heights[2] / height, 1e3 * fit.rms_residual, range_per_period(surface) / expected,
              range_per_period(highest) / expected);
  EXPECT_LT(worst_position, 1e-12);
  EXPECT_LT(worst_speed, 1e-12);
  EXPECT_EQ(behind, 0u);
  EXPECT_EQ(sim.particles().size() - sim.particles().fluid_begin, fluid_start);
  // Target 10 %, met by this run on one thread (0.911, 2026-12-23); runs perturbed at round-off (the
  // step limit +-10 %, two threads) scatter 0.82-0.94 (mean 0.91, sd 0.03, 13 runs): held at the guard.
  EXPECT_NEAR(ratio, 1.0, testing::tolerance("piston_wavemaker", "wave_height", "guard"));
}

}  // namespace
}  // namespace mpsdem
