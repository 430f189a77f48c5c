#pragma once
// A validated case, in SI units: everything read from case.toml, nothing derived from particles.
#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "mpsdem/bodies/prescribed_motion.hpp"
#include "mpsdem/core/vec.hpp"
#include "mpsdem/dem/contact_law.hpp"
#include "mpsdem/geometry/mound.hpp"
#include "mpsdem/mps/parameters.hpp"

namespace mpsdem {

template <int D>
struct WallSpec {
  enum class Type { Polyline, BoxTank };
  std::string name;
  Type type = Type::Polyline;
  std::vector<Vec<D>> points;     // polyline (2D): the wall surface, fluid on `fluid_side`
  // Polyline in 3D: the profile in the x-z plane ([x, z] points, fluid on `fluid_side` as seen
  // with y pointing into the page), extruded along y over [y_range[0], y_range[1]].
  std::vector<Vec<2>> profile;
  Vec<2> y_range = Vec<2>::Zero();
  bool fluid_left = true;
  bool closed = false;
  Vec<D> min = Vec<D>::Zero();    // box tank: the inner faces; open at the top
  Vec<D> max = Vec<D>::Zero();
  int layers = 0;                 // dummy layers behind the wall particles; 0 = enough for the kernel
  std::string material;           // non-empty: its wall particles are DEM panels of this material
  std::vector<int> dem_segments;  // polyline segments (or box faces) that carry DEM; empty = all
  // Instead of the two above: one material per segment ("" = no DEM there), e.g. a flume's
  // frictionless glass sides around a rough floor.
  std::vector<std::string> segment_materials;
};

// The DEM material of segment s of a wall ("" when it carries no DEM).
template <int D>
const std::string& segment_material(const WallSpec<D>& w, int s) {
  static const std::string none;
  if (!w.segment_materials.empty()) return w.segment_materials[static_cast<std::size_t>(s)];
  if (w.material.empty()) return none;
  const bool chosen = w.dem_segments.empty() ||
                      std::find(w.dem_segments.begin(), w.dem_segments.end(), s) != w.dem_segments.end();
  return chosen ? w.material : none;
}

// The straight parts of a wall (polyline segments; box tank faces, the open top excluded): what
// `dem_segments` indexes.
template <int D>
int wall_segment_count(const WallSpec<D>& w) {
  if (w.type == WallSpec<D>::Type::BoxTank) return 2 * D - 1;
  const std::size_t n = D == 2 ? w.points.size() : w.profile.size();
  return static_cast<int>(w.closed ? n : n - 1);
}

template <int D>
struct BodySpec {
  enum class Shape { Polygon, Box, Mound };
  std::string name;
  Shape shape = Shape::Polygon;
  std::vector<Vec<D>> polygon;        // 2D: the outline at t = 0 [m]
  // 3D polygon (a prism): the x-z outline ([x, z] points), extruded over y_range [m].
  std::vector<Vec<2>> profile;
  Vec<2> y_range = Vec<2>::Zero();
  Vec<D> min = Vec<D>::Zero();        // box corners before the initial rotation [m]
  Vec<D> max = Vec<D>::Zero();
  // 3D mound (Enet & Grilli's quasi-Gaussian slide, geometry/mound.hpp): its base's centre at t = 0,
  // the shape as drawn there before the rotation, which turns it about that point.
  Mound mound;
  Vec<D> base_centre = Vec<D>::Zero();
  // Box: turned by this angle about an axis through its centre at t = 0 (2D: about z); mound: about
  // its base's centre.
  double rotation_angle = 0.0;        // [rad]
  Vec<3> rotation_axis = Vec<3>::UnitY();  // 3D, unit
  double density = 0.0;               // kg/m^3; or
  double mass = 0.0;                  // kg (2D: per metre of width), when > 0 it wins
  Vec<D> velocity = Vec<D>::Zero();   // initial, of the centre of mass [m/s]
  Angular<D> angular_velocity = zero_angular<D>();  // [rad/s]
  std::array<bool, D> fixed_translation{};
  std::array<bool, AngularTraits<D>::dofs> fixed_rotation{};
  std::string material;               // non-empty: its boundary particles are DEM spheres
  std::vector<int> dem_segments;      // polygon edges (box faces) that carry DEM; empty = all
  int layers = 0;                     // dummy layers inside; 0 = enough for the kernel
  // Stabilisation of the explicit fluid-body coupling: the fluid loads are relaxed with the weight
  // M / (M + C rho_f V) (docs/theory.md); C = added_mass_coefficient, 0 turns it off.
  double added_mass_coefficient = 2.0;
  // Held at rest at its initial pose until this time [s] while the fluid settles around it (the
  // gate of an experiment); 0 = free from the start.
  double release_time = 0.0;
  // Prescribed translation from release_time on (bodies.motion); Free: moved by its loads.
  PrescribedMotion<D> motion;
};

struct DemContactSpec {
  std::string a, b;  // material names
  ContactParameters parameters;
};

struct DemSpec {
  double dt = 1.0e-6;                 // DEM sub-step [s]
  double radius = 0.5;                // DEM particle radius, in l0
  bool separate_initial_overlap = true;
  double overlap_limit = 1.0;         // a body overlapping deeper than this (in DEM radii) stops the run
  std::vector<DemContactSpec> contacts;
};

template <int D>
struct FluidRegionSpec {
  enum class Type { Polygon, Box };
  std::string name;
  Type type = Type::Box;
  std::vector<Vec<D>> polygon;    // 2D: the region
  std::vector<Vec<2>> profile;    // 3D polygon: [x, z] points, extruded over y_range
  Vec<2> y_range = Vec<2>::Zero();
  Vec<D> min = Vec<D>::Zero();    // the region (box) or its bounding box (polygon)
  Vec<D> max = Vec<D>::Zero();
  Vec<D> velocity = Vec<D>::Zero();
};

template <int D>
struct ProbeSpec {
  enum class Type { Pressure, WaveGauge, SurgeFront, Velocity, WallForce, RunUp };
  std::string name;
  Type type = Type::Pressure;
  Vec<D> position = Vec<D>::Zero();  // pressure, velocity: the point; wave gauge: horizontal position
  double radius = 0.0;               // pressure, velocity: averaging radius [m]; wave gauge: half-width [m];
                                     // run-up: reach from the wall's particles [m]
  int wall = -1;                     // wall force, run-up: index into CaseSpec::walls
  bool in_box = false;               // wall force, run-up: only the wall's particles inside [box_min, box_max]
  Vec<D> box_min = Vec<D>::Zero();   // [m]
  Vec<D> box_max = Vec<D>::Zero();
  Vec<D> direction = Vec<D>::Zero(); // surge front: the direction of travel
  double surface_offset = 0.0;       // wave gauge, surge front, run-up: half a spacing beyond the last
                                     // particle's centre, where its cell (its water) ends [m]
  // Wave gauge with method = "number_density": the surface where the fluid's number-density field
  // (eq. 3's weight at `radius`) falls to this value, half its mean in the bulk; 0: the highest
  // particle's cell (method = "highest_particle").
  double surface_density = 0.0;
};

struct TimeSpec {
  double end = 0.0;       // [s]
  bool adaptive = false;  // CFL-limited when true
  double dt = 0.0;        // fixed step [s]
  double cfl = 0.2;       // dt <= cfl * l0 / max|u|
  double dt_max = 0.0;    // [s]
  double dt_min = 0.0;    // [s]: a step below this stops the run
  // The still water's start (coupling/settling.hpp): until settle_until the fluid's velocities
  // decay as du/dt = -u / settle_damping_time, so the lattice's re-packing dies out before the run
  // proper begins; 0 = no settling.
  double settle_until = 0.0;          // [s]
  double settle_damping_time = 5e-3;  // [s]
};

struct OutputSpec {
  double interval = 0.0;        // VTK frames every `interval` seconds
  double probe_interval = 0.0;  // probe rows every `probe_interval` seconds; 0 = every step
  bool vtk = true;
};

// Checkpoints (run/checkpoint.hpp): the complete state, rewritten in place, so a run can resume.
struct CheckpointSpec {
  std::size_t every_steps = 0;  // every so many steps; 0 = not by step count
  double every_minutes = 30.0;  // and every so many minutes of wall time; 0 = not by wall time
};

template <int D>
struct CaseSpec {
  std::string name;
  std::string description;
  MpsParameters<D> mps;
  TimeSpec time;
  OutputSpec output;
  CheckpointSpec checkpoint;
  double fluid_clearance = 0.5;       // fluid lattice nodes closer than this (in l0) to a solid are dropped
  Vec<D> lattice_origin = Vec<D>::Zero();  // set to (l0/2, ...) by the reader unless given
  bool lattice_origin_given = false;       // numerics.lattice_origin or lattice_anchor in the case
  double neighbor_skin = 0.2;         // Verlet skin, in l0
  std::size_t sort_interval = 100;    // the fluid sorted by neighbour cell every so many steps; 0 = never
  bool remove_escaped_fluid = false;  // fluid leaving the domain box is removed and counted, not a fault
  double max_particles = 5.0e7;       // refuse bigger cases before allocating
  std::vector<WallSpec<D>> walls;
  std::vector<FluidRegionSpec<D>> fluid_regions;
  std::vector<ProbeSpec<D>> probes;
  std::vector<BodySpec<D>> bodies;
  DemSpec dem;
};

}  // namespace mpsdem
