#pragma once
// Wall time accumulated per phase of the step, for the progress line, run.json and benchmarks.
#include <array>
#include <chrono>
#include <string_view>

namespace mpsdem {

enum class Phase : int {
  Neighbors,
  Explicit,       // viscosity + gravity prediction
  DensitySurface, // number density and free-surface detection
  PpeAssembly,    // divergence + matrix assembly
  PpeSetup,       // the solver's preconditioner setup (AMG hierarchy), on the steps that rebuild it
  PpeSolve,       // the iterations
  Correction,     // pressure gradient and update
  Bodies,         // hydrodynamic loads, DEM sub-steps, placing body particles
  Output,
  Count
};

inline constexpr std::array<std::string_view, static_cast<int>(Phase::Count)> kPhaseNames = {
    "neighbors", "explicit", "density_surface", "ppe_assembly", "ppe_setup", "ppe_solve", "correction",
    "bodies", "output"};

class PhaseTimer {
 public:
  using Clock = std::chrono::steady_clock;
  class Scope {
   public:
    Scope(PhaseTimer& t, Phase p) : t_(t), p_(p), start_(Clock::now()) {}
    ~Scope() { t_.add(p_, std::chrono::duration<double>(Clock::now() - start_).count()); }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    PhaseTimer& t_;
    Phase p_;
    Clock::time_point start_;
  };
  Scope scope(Phase p) { return Scope(*this, p); }
  void add(Phase p, double seconds) { seconds_[static_cast<int>(p)] += seconds; }
  double seconds(Phase p) const { return seconds_[static_cast<int>(p)]; }
  double total() const {
    double s = 0;
    for (double x : seconds_) s += x;
    return s;
  }

 private:
  std::array<double, static_cast<int>(Phase::Count)> seconds_{};
};

}  // namespace mpsdem
