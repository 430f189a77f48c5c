// End-to-end benchmark: fixed scenarios, run in-process, one table row each (docs/performance.md).
//   mpsdem_bench [--list] [scenario ...] [--steps N | --time T] [--set key=value ...]
// --time T: as many steps as reach T seconds of simulated time (a whole run, e.g. the Heinrich
// slide's 1.5 s, with a CFL step whose count is not known beforehand).
#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "mpsdem/coupling/simulation.hpp"
#include "mpsdem/setup/read_case.hpp"

namespace {

using namespace mpsdem;

struct Scenario {
  std::string file;                    // relative to bench/cases ("../../cases/..." for shipped cases)
  std::vector<std::string> overrides;  // --set style
  int steps;                           // default number of steps to time
};

const std::map<std::string, Scenario>& scenarios() {
  static const std::map<std::string, Scenario> s = {
      {"dam_break_l0.01", {"dam_break_1x2.toml", {"numerics.spacing=0.01"}, 100}},
      {"dam_break_l0.005", {"dam_break_1x2.toml", {"numerics.spacing=0.005"}, 40}},
      {"dam_break_200k", {"dam_break_1x2.toml", {"numerics.spacing=0.00316"}, 20}},
      // The paper's case at its resolution and steps (fluid 1e-4 s, DEM 1e-6 s): 1000 steps = 0.1 s,
      // the wedge free from the start (no settling hold) so that every step has DEM contact.
      {"heinrich_submarine", {"../../cases/heinrich_submarine/case.toml", {"bodies[0].release_time=0", "time.settle_until=0"}, 1000}},
      {"heinrich_submarine_cfl",
       {"../../cases/heinrich_submarine/case.toml",
        {"bodies[0].release_time=0", "time.settle_until=0", "time.dt=", "time.cfl=0.2", "time.dt_max=5e-4"}, 200}},
      {"hydrostatic_3d_100k", {"../../cases/hydrostatic_3d/case.toml", {"numerics.spacing=0.00215"}, 10}},
  };
  return s;
}

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

toml::table scenario_case(const Scenario& sc, const std::vector<std::string>& extra) {
  toml::table root = parse_case_file(std::string(MPSDEM_BENCH_DIR) + "/cases/" + sc.file);
  apply_overrides(root, sc.overrides);
  apply_overrides(root, extra);
  return root;
}

template <int D>
void run(const std::string& name, const toml::table& root, int steps, double until) {
  Simulation<D> sim(build_scene(read_case<D>(root)));
  const std::size_t particles = sim.particles().size();
  const std::size_t fluid = sim.particles().fluid_count();
  sim.timer() = PhaseTimer{};
  long long iterations = 0;
  double simulated = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  if (until > 0.0) steps = 0;
  for (int k = 0; until > 0.0 ? simulated < until * (1.0 - 1e-12) : k < steps; ++k) {
    const double dt = sim.next_dt();
    iterations += sim.advance(dt).fluid.solve.iterations;
    simulated += dt;
    if (until > 0.0) ++steps;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& tm = sim.timer();
  fmt::print("{:<18} {:>9} {:>9} {:>6} {:>9.3f} {:>10.1f} {:>10.3g} {:>8.3f} {:>8.0f} {:>7.1f} |", name, fluid,
             particles, steps, wall, wall / simulated, double(fluid) * steps / wall,
             1e6 * wall / (double(fluid) * steps), peak_rss_mb(), double(iterations) / steps);
  for (int p = 0; p < static_cast<int>(Phase::Count); ++p) {
    fmt::print(" {:>5.1f}", 100.0 * tm.seconds(static_cast<Phase>(p)) / wall);
  }
  fmt::print("\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> names, sets;
  int steps = 0;
  double until = 0.0;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--list")) {
      for (const auto& [n, s] : scenarios()) fmt::print("{}\n", n);
      return 0;
    }
    if (!std::strcmp(argv[a], "--steps") && a + 1 < argc) {
      steps = std::atoi(argv[++a]);
      continue;
    }
    if (!std::strcmp(argv[a], "--time") && a + 1 < argc) {
      until = std::atof(argv[++a]);
      continue;
    }
    if (!std::strcmp(argv[a], "--set") && a + 1 < argc) {
      sets.push_back(argv[++a]);
      continue;
    }
    names.push_back(argv[a]);
  }
  if (names.empty()) {
    for (const auto& [n, s] : scenarios()) names.push_back(n);
  }
  fmt::print("threads: {}\n", omp_get_max_threads());
  fmt::print("{:<18} {:>9} {:>9} {:>6} {:>9} {:>10} {:>10} {:>8} {:>8} {:>7} | % of wall time:", "scenario", "fluid",
             "particles", "steps", "wall [s]", "wall/sim s", "pstep/s", "us/pstep", "RSS [MB]", "PPE it");
  for (auto n : kPhaseNames) fmt::print(" {}", n);
  fmt::print("\n");
  for (const auto& n : names) {
    auto it = scenarios().find(n);
    if (it == scenarios().end()) {
      fmt::print(stderr, "unknown scenario '{}' (--list shows them)\n", n);
      return 2;
    }
    const toml::table root = scenario_case(it->second, sets);
    (case_dimension(root) == 3 ? run<3> : run<2>)(n, root, steps > 0 ? steps : it->second.steps, until);
  }
  return 0;
}
