#pragma once
// Test helpers: load a shipped case (with --set style overrides) and step it in-process.
#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "mpsdem/coupling/simulation.hpp"
#include "mpsdem/setup/read_case.hpp"

namespace mpsdem::testing {

inline std::string case_path(const std::string& name, const std::string& file = "case.toml") {
  return std::string(MPSDEM_SOURCE_DIR) + "/cases/" + name + "/" + file;
}

// MPSDEM_TEST_SET="key=value;key=value": overrides applied to every case the tests load, after
// the test's own (a study of a setting across the suite, e.g. numerics.re_density=2.6; a test
// whose own override it replaces measures something else then, so read its numbers with care).
inline std::vector<std::string> suite_overrides() {
  std::vector<std::string> out;
  const char* env = std::getenv("MPSDEM_TEST_SET");
  if (!env) return out;
  std::string all(env);
  for (std::size_t from = 0; from <= all.size();) {
    const std::size_t to = std::min(all.find(';', from), all.size());
    if (to > from) out.push_back(all.substr(from, to - from));
    from = to + 1;
  }
  return out;
}

template <int D>
Simulation<D> load_simulation(const std::string& name, const std::vector<std::string>& overrides = {},
                              const std::string& file = "case.toml") {
  toml::table root = parse_case_file(case_path(name, file));
  apply_overrides(root, overrides);
  apply_overrides(root, suite_overrides());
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
