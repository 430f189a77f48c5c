#pragma once
// Point pressure and velocity probes, wave gauges, the surge front, run-up on a wall and the
// fluid's force on a fixed wall, each sampled into probes/<name>.csv.
#include <filesystem>
#include <string>
#include <vector>

#include "mpsdem/io/csv_series.hpp"
#include "mpsdem/particles/particle_set.hpp"
#include "mpsdem/setup/case_spec.hpp"
#include "mpsdem/geometry/point_grid.hpp"
#include "mpsdem/mps/kernel.hpp"
#include "mpsdem/setup/scene.hpp"

namespace mpsdem {

// Kernel-weighted mean pressure of the fluid and wall particles within `radius` of `point`
// (weights of eq. 3 with re = radius); 0 when no particle is there (dry).
template <int D>
double probe_pressure(const ParticleSet<D>& ps, const Vec<D>& point, double radius);

// Highest fluid particle (vertical = last axis) within `half_width` horizontally of `point`;
// NaN when there is no fluid there.
template <int D>
double probe_elevation(const ParticleSet<D>& ps, const Vec<D>& point, double half_width);

// The surface on the vertical line through `point` (its horizontal components): the highest height
// at which sum_j w(|r - x_j|) over the fluid particles (eq. 3's weight at `radius`) reaches
// `threshold`; NaN when it reaches it nowhere (dry). A continuous function of the particles'
// positions, where the highest particle jumps as particles cross the gauge's strip.
template <int D>
double probe_surface_by_density(const ParticleSet<D>& ps, const Vec<D>& point, double radius, double threshold);

// Largest projection of a fluid particle's position on `direction`.
template <int D>
double probe_front(const ParticleSet<D>& ps, const Vec<D>& direction);

// Kernel-weighted mean velocity of the fluid particles within `radius` of `point` (weights of
// eq. 3 with re = radius); NaN in every component when no fluid particle is there (dry).
template <int D>
Vec<D> probe_velocity(const ParticleSet<D>& ps, const Vec<D>& point, double radius);

// The fluid's pressure force on a set of solid particles: the reaction to the part of each fluid
// particle's pressure force (-V grad p, grad p of eq. 4 as -D^T p: (p_i + p_j), a dummy's p_j taken
// as 0) that comes from its pairs with them, V = l0^d. Summed over all the solids, the exact
// momentum the fluid gives the walls through the pressure (in still water: its weight).
// `grid`: the solid particles, cell >= re; `reach`: their bounding box widened by re (bounding_box;
// fluid outside it is skipped). dummy_pressure: the dummies carry their wall particle's pressure
// in the gradient (the paper's "laplacian" operator).
template <int D>
Vec<D> probe_wall_force(const ParticleSet<D>& ps, const PointGrid<D>& grid, const std::pair<Vec<D>, Vec<D>>& reach,
                        const Kernel& w, double n0, double volume, bool dummy_pressure = false);

// The bounding box of some particles, widened by `margin` (the probes skip fluid outside it).
template <int D>
std::pair<Vec<D>, Vec<D>> bounding_box(const ParticleSet<D>& ps, const std::vector<std::uint32_t>& ids, double margin);

// The fluid's pressure force on one fixed wall (or on its particles inside a box), as
// probe_wall_force; the wall's particles are taken from the scene when constructed (fixed walls do
// not move).
template <int D>
class WallForceProbe {
 public:
  WallForceProbe() = default;
  // box: {min, max}, or nullptr for the whole wall.
  WallForceProbe(const Scene<D>& scene, int wall, const std::pair<Vec<D>, Vec<D>>* box);
  Vec<D> force(const ParticleSet<D>& ps) const;
  std::size_t particles() const { return particles_; }

 private:
  std::size_t particles_ = 0;
  PointGrid<D> grid_{1.0};
  std::pair<Vec<D>, Vec<D>> reach_{Vec<D>::Zero(), Vec<D>::Zero()};
  Kernel w_{0.0};
  double n0_ = 0.0, volume_ = 0.0;
  bool dummy_pressure_ = false;
};

// Run-up on a wall: the highest fluid particle (vertical = last axis) within `reach` of any of the
// wall's particles (or those inside a box), plus half a spacing; NaN when no fluid is that near.
template <int D>
class RunUpProbe {
 public:
  RunUpProbe() = default;
  RunUpProbe(const Scene<D>& scene, int wall, const std::pair<Vec<D>, Vec<D>>* box, double reach);
  double elevation(const ParticleSet<D>& ps) const;

 private:
  PointGrid<D> grid_{1.0};
  Vec<D> lo_ = Vec<D>::Zero(), hi_ = Vec<D>::Zero();  // the particles' bounding box, widened by the reach
  double reach_ = 0.0, offset_ = 0.0;
};

// One line saying what a probe measures (the first comment line of its CSV; `mpsdem check`).
template <int D>
std::string describe_probe(const Scene<D>& scene, const ProbeSpec<D>& s);

template <int D>
class ProbeSet {
 public:
  ProbeSet() = default;
  // The scene's probes (spec.probes); a wall-force probe takes its wall's particles (inside its
  // box, if it has one) from the scene as it is now (fixed walls do not move).
  ProbeSet(const Scene<D>& scene, const std::filesystem::path& dir);
  void sample(double time, const ParticleSet<D>& ps);
  void flush() const;
  void load_existing(double t_max);  // resume
  std::size_t size() const { return specs_.size(); }

 private:
  std::vector<ProbeSpec<D>> specs_;
  std::vector<CsvSeries> series_;
  std::vector<WallForceProbe<D>> walls_;  // per probe (empty but for wall forces)
  std::vector<RunUpProbe<D>> run_ups_;    // per probe (empty but for run-ups)
};

}  // namespace mpsdem
