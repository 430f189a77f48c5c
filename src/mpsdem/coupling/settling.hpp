#pragma once
// The still water's start: the fluid starts on a lattice at rest, and the lattice re-packs under
// its own weight in the first tenths of a second (docs/theory.md, "The square lattice buckles
// under pressure"), leaving the water in motion (0.2 m/s rms in the Heinrich flume 0.2 s after the
// start). Until time.settle_until the fluid's velocities decay as du/dt = -u / settle_damping_time,
// so the water is at rest when the run proper (a body's release) begins, as in an experiment.
#include <algorithm>
#include <cmath>

#include "mpsdem/particles/particle_set.hpp"
#include "mpsdem/setup/case_spec.hpp"

namespace mpsdem {

// The factor on the fluid's velocities for the step [t, t + dt]: exp(-overlap / damping time),
// with overlap the part of the step before settle_until (1 after it, or without settling).
inline double settling_factor(const TimeSpec& s, double t, double dt) {
  const double overlap = std::clamp(s.settle_until - t, 0.0, dt);
  return overlap > 0.0 ? std::exp(-overlap / s.settle_damping_time) : 1.0;
}

template <int D>
void damp_fluid_velocities(ParticleSet<D>& ps, double factor) {
  if (factor == 1.0) return;
#pragma omp parallel for schedule(static)
  for (std::size_t i = ps.fluid_begin; i < ps.size(); ++i) ps.v[i] *= factor;
}

}  // namespace mpsdem
