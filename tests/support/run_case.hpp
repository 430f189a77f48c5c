#pragma once
// Test helpers: load a shipped case (with --set style overrides) and step it in-process.
#include <string>
#include <vector>

#include "mpsdem/coupling/simulation.hpp"
#include "mpsdem/setup/read_case.hpp"

namespace mpsdem::testing {

inline std::string case_path(const std::string& name, const std::string& file = "case.toml") {
  return std::string(MPSDEM_SOURCE_DIR) + "/cases/" + name + "/" + file;
}

template <int D>
Simulation<D> load_simulation(const std::string& name, const std::vector<std::string>& overrides = {},
                              const std::string& file = "case.toml") {
  toml::table root = parse_case_file(case_path(name, file));
  apply_overrides(root, overrides);
  return Simulation<D>(build_scene(read_case<D>(root)));
}

// Steps until `t_end`, calling f(sim) after every step.
template <int D, class F>
void run_until(Simulation<D>& sim, double t_end, F&& f) {
  while (sim.time() < t_end - 1e-12 && !sim.finished()) {
    sim.advance(sim.next_dt());
    sim.check_state();
    f(sim);
  }
}

}  // namespace mpsdem::testing
