// Lobovsky et al. (2014), H = 0.3 m: arrival of the first impact at the 3 mm sensor.
#include <gtest/gtest.h>

#include <cmath>

#include "support/reference.hpp"
#include "support/run_case.hpp"
#include "mpsdem/probes/probes.hpp"

namespace mpsdem {
namespace {

TEST(Lobovsky, ImpactArrivalCoarse) {
  auto sim = testing::load_simulation<2>("dam_break_lobovsky_2d", {"numerics.spacing=0.01", "time.end=0.7"});
  const double H = 0.3, g = 9.81, rho = sim.spec().mps.density;
  const auto& probe = sim.spec().probes[0];
  std::vector<double> T, P;
  testing::run_until(sim, 0.7, [&](const Simulation<2>& s) {
    T.push_back(s.time() * std::sqrt(g / H));
    P.push_back(probe_pressure(s.particles(), probe.position, probe.radius) / (rho * g * H));
  });
  const auto ref = testing::read_reference("dam_break_lobovsky_2d", "lobovsky_2014_H300_sensor1_z3mm.csv");
  const auto rt = ref.column("T"), rp = ref.column("value");
  auto first_above = [](const std::vector<double>& t, const std::vector<double>& p, double level) {
    for (std::size_t k = 0; k < p.size(); ++k)
      if (p[k] > level) return t[k];
    return std::nan("");
  };
  const double t_sim = first_above(T, P, 0.5), t_ref = first_above(rt, rp, 0.5);
  double peak = 0.0;
  for (double p : P) peak = std::max(peak, p);
  std::printf("impact arrival T = %.3f (measured %.3f, %+.1f %%), peak p/(rho g H) = %.2f (measured %.2f)\n",
              t_sim, t_ref, 100 * (t_sim - t_ref) / t_ref, peak, 2.843);
  EXPECT_NEAR(t_sim, t_ref, testing::tolerance("dam_break_lobovsky_2d", "impact_arrival") * t_ref);
}

}  // namespace
}  // namespace mpsdem
