// A linear standing wave (cases/standing_wave: the first sloshing mode of a closed tank, released
// from rest with eta = a cos(k x), k = pi / L): its period against linear theory,
// T = 2 pi / sqrt(g k tanh(k h)), and its decay per period, which an inviscid wave does not have
// (viscous decay at nu = 1e-6 m^2/s: 0.03 % per period, Lamb 1932, sec. 348).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "support/reference.hpp"
#include "support/run_case.hpp"

namespace mpsdem {
namespace {

// The surface's first mode, (2/N) sum_c (eta_c - mean) cos(k x_c), eta_c the highest fluid centre
// of column c (columns l0 wide from the left wall).
double surface_mode(const ParticleSet<2>& ps, double tank, double l0) {
  const int columns = static_cast<int>(std::lround(tank / l0));
  std::vector<double> top(columns, -1e9);
  for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) {
    const int c = std::clamp(static_cast<int>(ps.x[i].x() / l0), 0, columns - 1);
    top[c] = std::max(top[c], ps.x[i].y());
  }
  double mean = 0.0;
  for (double t : top) mean += t / columns;
  const double k = M_PI / tank;
  double mode = 0.0;
  for (int c = 0; c < columns; ++c) mode += 2.0 / columns * (top[c] - mean) * std::cos(k * (c + 0.5) * l0);
  return mode;
}

TEST(StandingWave, PeriodAndDecayAgainstLinearTheory) {
  const double tank = 0.68, depth = 0.3, g = 9.81;
  auto sim = testing::load_simulation<2>("standing_wave", {"output.interval=1.0"});
  const double l0 = sim.spec().mps.spacing;  // the columns of the surface's mode: one per spacing
  const double end = sim.spec().time.end;
  const std::size_t fluid_start = sim.particles().size() - sim.particles().fluid_begin;
  std::vector<double> t{0.0}, mode{surface_mode(sim.particles(), tank, l0)};
  testing::run_until(sim, end, [&](const Simulation<2>& s) {
    t.push_back(s.time());
    mode.push_back(surface_mode(s.particles(), tank, l0));
  });
  // Zero crossings (linear interpolation), with hysteresis: one counts when the mode next reaches
  // the other side's +-10 % of its start (particle-scale noise crosses zero many times as the
  // mode passes through it); between them, the largest |mode|.
  const double band = 0.1 * std::abs(mode.front());
  std::vector<double> crossings, peaks;
  int state = mode.front() > 0.0 ? 1 : -1;
  double last_zero = 0.0, peak = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if ((mode[i - 1] > 0.0) != (mode[i] > 0.0)) last_zero = t[i - 1] - mode[i - 1] * (t[i] - t[i - 1]) / (mode[i] - mode[i - 1]);
    if (state * mode[i] < -band) {
      if (!crossings.empty()) peaks.push_back(peak);
      crossings.push_back(last_zero);
      state = -state;
      peak = 0.0;
    }
    peak = std::max(peak, std::abs(mode[i]));
  }
  ASSERT_GE(crossings.size(), 5u) << "fewer than two periods seen";
  // A period is two consecutive half periods (the mode may oscillate about a small offset).
  const double period = 2.0 * (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  const double k = M_PI / tank;
  const double theory = 2.0 * M_PI / std::sqrt(g * k * std::tanh(k * depth));
  // Decay per period: the half-period peaks two apart, geometric mean.
  double decay = 1.0;
  if (peaks.size() > 2) decay = std::pow(peaks.back() / peaks.front(), 2.0 / static_cast<double>(peaks.size() - 1));
  std::printf("standing wave at l0 = %.3f m: initial mode %.4f m; %zu zero crossings; period %.4f s against %.4f s "
              "(ratio %.3f); first half-period peak %.4f m, amplitude kept per period %.3f; fluid %zu -> %zu\n",
              l0, mode.front(), crossings.size(), period, theory, period / theory, peaks.empty() ? 0.0 : peaks.front(),
              decay, fluid_start, sim.particles().size() - sim.particles().fluid_begin);
  EXPECT_EQ(sim.particles().size() - sim.particles().fluid_begin, fluid_start);
  EXPECT_NEAR(period / theory, 1.0, testing::tolerance("standing_wave", "period"));
  EXPECT_NEAR(decay, 1.0, testing::tolerance("standing_wave", "decay_per_period"));
}

}  // namespace
}  // namespace mpsdem
