#include "mpsdem/setup/read_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "mpsdem/core/error.hpp"
#include "mpsdem/geometry/polygon.hpp"
#include "mpsdem/mps/kernel.hpp"
#include "mpsdem/mps/pressure_solver.hpp"
#include "mpsdem/setup/toml_reader.hpp"

namespace mpsdem {

toml::table parse_case_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "case file not found");
  if (std::filesystem::is_directory(path)) throw InputError(path, "is a folder, not a case file");
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& s = e.source().begin;
    throw InputError(path, fmt::format("TOML syntax error at line {}, column {}: {}", s.line,
                                       s.column, e.description()));
  }
}

namespace {

// "walls[1].points" -> {"walls", 1}, {"points", -1}
struct PathPart {
  std::string key;
  long index = -1;
};

std::vector<PathPart> split_path(const std::string& path) {
  std::vector<PathPart> parts;
  std::stringstream ss(path);
  std::string item;
  static const std::regex re(R"(^([A-Za-z0-9_\-]+)(\[([0-9]+)\])?$)");
  while (std::getline(ss, item, '.')) {
    std::smatch m;
    if (!std::regex_match(item, m, re)) throw InputError(path, "malformed key in --set");
    PathPart p{m[1].str(), m[3].matched ? std::stol(m[3].str()) : -1};
    parts.push_back(p);
  }
  if (parts.empty()) throw InputError(path, "empty key in --set");
  return parts;
}

}  // namespace

void apply_overrides(toml::table& root, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError(o, "--set expects key=value (for example numerics.spacing=0.02)");
    }
    const std::string path = o.substr(0, eq);
    const std::string text = o.substr(eq + 1);
    const bool remove = text.empty();  // "key=" removes the key (back to its default)
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + text);
    } catch (const toml::parse_error&) {
      parsed = toml::table{};
      parsed.insert("v", text);  // a bare word: take it as a string
    }
    const auto parts = split_path(path);
    toml::table* t = &root;
    for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
      const auto& part = parts[k];
      toml::node* next = t->get(part.key);
      if (part.index >= 0) {
        toml::array* a = next ? next->as_array() : nullptr;
        if (!a || static_cast<std::size_t>(part.index) >= a->size() || !(*a)[part.index].is_table()) {
          throw InputError(path, fmt::format("no table {}[{}] in the case", part.key, part.index));
        }
        t = (*a)[part.index].as_table();
      } else {
        if (!next) next = t->insert(part.key, toml::table{}).first->second.as_table();
        if (!next->is_table()) throw InputError(path, part.key + " is not a table");
        t = next->as_table();
      }
    }
    const auto& last = parts.back();
    if (last.index >= 0) throw InputError(path, "--set cannot replace one element of an array");
    if (remove) {
      t->erase(last.key);
    } else {
      t->insert_or_assign(last.key, *parsed.get("v"));
    }
  }
}

int case_dimension(const toml::table& root) {
  const toml::node* c = root.get("case");
  if (!c || !c->is_table()) throw InputError("case", "required table [case] is missing");
  const toml::node* d = c->as_table()->get("dimension");
  if (!d) throw InputError("case.dimension", "required (2 or 3)");
  if (!d->is_integer()) throw InputError("case.dimension", "expected the integer 2 or 3");
  const auto v = d->as_integer()->get();
  if (v != 2 && v != 3) throw InputError("case.dimension", fmt::format("must be 2 or 3 (got {})", v));
  return static_cast<int>(v);
}

namespace {

const std::regex kName(R"(^[A-Za-z0-9_\-]+$)");

std::string read_name(TomlReader& t, const std::string& fallback, std::set<std::string>& seen) {
  std::string name = t.string("name", fallback);
  if (!std::regex_match(name, kName)) {
    t.fail("name", fmt::format("'{}' must be letters, digits, '_' or '-' (it names files)", name));
  }
  if (!seen.insert(name).second) t.fail("name", fmt::format("'{}' is used twice", name));
  return name;
}

template <int D>
void read_numerics(TomlReader& t, CaseSpec<D>& c) {
  auto& m = c.mps;
  m.spacing = t.positive("spacing");
  m.re_density = t.number("re_density", 2.1);
  if (!(m.re_density > 1.0 && m.re_density <= 6.0)) {
    t.fail("re_density", fmt::format("must be in (1, 6] particle spacings (got {})", m.re_density));
  }
  m.re_laplacian = t.number("re_laplacian", 4.0);
  if (!(m.re_laplacian > 1.0 && m.re_laplacian <= 6.0)) {
    t.fail("re_laplacian", fmt::format("must be in (1, 6] particle spacings (got {})", m.re_laplacian));
  }
  m.gamma = t.number("gamma", 0.01);
  if (!(m.gamma >= 0.0 && m.gamma <= 1.0)) t.fail("gamma", fmt::format("must be in [0, 1] (got {})", m.gamma));
  m.gamma_speed = t.number("gamma_speed", 0.0);
  if (!(m.gamma_speed >= 0.0 && m.gamma_speed <= 1e6)) {
    t.fail("gamma_speed", fmt::format("must be in [0, 1e6] m/s; 0 = gamma per step as in the paper (got {})", m.gamma_speed));
  }
  m.expansion_weight = t.number("expansion_weight", m.expansion_weight);
  if (!(m.expansion_weight >= 0.0 && m.expansion_weight <= 1.0)) {
    t.fail("expansion_weight", fmt::format("must be in [0, 1]; 1 = the paper's symmetric density term (got {})", m.expansion_weight));
  }
  m.pressure_operator = t.choice("pressure_operator", {"consistent", "laplacian"}, "consistent") == "consistent"
                            ? PressureOperator::Consistent
                            : PressureOperator::Laplacian;
  const std::string correction =
      t.choice("gradient_correction", {"none", "moment_matrix", "moment_matrix_pairs"}, "none");
  m.gradient_correction = correction == "moment_matrix"         ? GradientCorrection::MomentMatrix
                          : correction == "moment_matrix_pairs" ? GradientCorrection::MomentMatrixPairs
                                                                : GradientCorrection::None;
  if (m.gradient_correction != GradientCorrection::None && m.pressure_operator != PressureOperator::Consistent) {
    t.fail("gradient_correction", fmt::format("\"{}\" needs pressure_operator = \"consistent\" (it corrects -D^T "
                                              "inside the projection)", correction));
  }
  m.normal_wall_pairs = t.choice("wall_pairs", {"offset", "normal"}, "offset") == "normal";
  if (m.normal_wall_pairs && m.gradient_correction != GradientCorrection::MomentMatrixPairs) {
    t.fail("wall_pairs", fmt::format("\"normal\" needs gradient_correction = \"moment_matrix_pairs\" (its moment "
                                     "matrix restores the support the projected pairs leave out; got \"{}\")", correction));
  }
  const std::string near_surface = t.choice("near_surface_gradient", {"plain", "corrected"}, "corrected");
  m.plain_gradient_near_surface = near_surface == "plain";
  if (m.plain_gradient_near_surface && m.gradient_correction == GradientCorrection::None) {
    t.fail("near_surface_gradient", "\"plain\" leaves the gradient correction off next to the free surface; it needs "
                                    "gradient_correction = \"moment_matrix\" or \"moment_matrix_pairs\"");
  }
  const std::string arrangement = t.choice("initial_arrangement", {"square", "hexagonal", "fcc"}, "square");
  m.arrangement = arrangement == "hexagonal" ? FluidArrangement::Hexagonal
                  : arrangement == "fcc"     ? FluidArrangement::Fcc
                                             : FluidArrangement::Square;
  if (D == 3 && m.arrangement == FluidArrangement::Hexagonal) {
    t.fail("initial_arrangement", "\"hexagonal\" is the 2D close packing; in 3D use \"fcc\"");
  }
  if (D == 2 && m.arrangement == FluidArrangement::Fcc) {
    t.fail("initial_arrangement", "\"fcc\" is the 3D close packing; in 2D use \"hexagonal\"");
  }
  m.laplacian_weight = t.number("laplacian_weight", 1.0);
  if (!(m.laplacian_weight >= 0.0)) t.fail("laplacian_weight", fmt::format("must be >= 0 (got {})", m.laplacian_weight));
  m.clamp_negative_pressure = t.boolean("clamp_negative_pressure", true);
  m.tensile_control = t.boolean("tensile_control", true);
  m.surface_pressure_hydrostatic = t.choice("surface_pressure", {"zero", "hydrostatic"}, "zero") == "hydrostatic";
  m.contact_film = t.boolean("contact_film", true);
  m.wall_guard = t.boolean("wall_guard", true);
  m.pressure_solver = t.choice("pressure_solver", pressure_solver_names(), default_pressure_solver());
  m.solver_tolerance = t.positive("solver_tolerance", 1.0e-8);
  if (m.solver_tolerance >= 1.0) t.fail("solver_tolerance", "must be < 1 (a relative residual)");
  m.solver_max_iterations = static_cast<int>(t.integer("solver_max_iterations", 2000));
  if (m.solver_max_iterations < 1) t.fail("solver_max_iterations", "must be >= 1");
  m.amg_reuse = static_cast<int>(t.integer("amg_reuse", 10));
  if (m.amg_reuse < 1 || m.amg_reuse > 1000) t.fail("amg_reuse", fmt::format("must be in [1, 1000] (got {})", m.amg_reuse));
  m.amg_on_sparsified = t.choice("amg_matrix", {"sparsified", "compact"}, "sparsified") == "sparsified";
  c.fluid_clearance = t.number("fluid_clearance", 0.5);
  if (!(c.fluid_clearance >= 0.0 && c.fluid_clearance < 1.5)) {
    t.fail("fluid_clearance", fmt::format("must be in [0, 1.5) particle spacings (got {})", c.fluid_clearance));
  }
  // Fluid particles at cell centres: (k + 1/2) l0 from the origin. An anchor is a corner of the
  // cells, so a face through it stays half a spacing from the water at any spacing.
  if (t.has("lattice_origin") && t.has("lattice_anchor")) {
    t.fail("lattice_anchor", "give lattice_origin or lattice_anchor, not both (origin = anchor + l0/2)");
  }
  c.lattice_origin_given = t.has("lattice_anchor") || t.has("lattice_origin");
  c.lattice_origin = t.has("lattice_anchor")
                         ? Vec<D>(t.vec<D>("lattice_anchor").array() + 0.5 * m.spacing)
                         : t.vec<D>("lattice_origin", Vec<D>::Constant(0.5 * m.spacing));
  c.neighbor_skin = t.number("neighbor_skin", 0.2);
  if (!(c.neighbor_skin >= 0.0 && c.neighbor_skin <= 2.0)) {
    t.fail("neighbor_skin", fmt::format("must be in [0, 2] particle spacings (got {})", c.neighbor_skin));
  }
  const auto sort_interval = t.integer("sort_interval", 100);
  if (sort_interval < 0) t.fail("sort_interval", fmt::format("must be >= 0 steps (0: never; got {})", sort_interval));
  c.sort_interval = static_cast<std::size_t>(sort_interval);
  c.max_particles = t.positive("max_particles", 5.0e7);
  c.remove_escaped_fluid = t.boolean("remove_escaped_fluid", false);
  if (auto fs = t.optional_table("free_surface")) {
    m.surface_density = fs->number("density_ratio", 0.80);
    m.surface_check = fs->number("check_ratio", 0.97);
    m.surface_asymmetry = fs->number("asymmetry", 0.9);
    if (!(m.surface_density > 0.0 && m.surface_density < 1.0)) {
      fs->fail("density_ratio", fmt::format("must be in (0, 1) (got {})", m.surface_density));
    }
    if (!(m.surface_check >= m.surface_density && m.surface_check <= 1.0)) {
      fs->fail("check_ratio", fmt::format("must be in [density_ratio, 1] (got {})", m.surface_check));
    }
    if (!(m.surface_asymmetry > 0.0)) fs->fail("asymmetry", "must be > 0");
    fs->finish();
  }
  t.finish();
}

void read_time(TomlReader& t, TimeSpec& s) {
  s.end = t.positive("end");
  const bool fixed = t.has("dt");
  const bool cfl = t.has("cfl");
  if (fixed == cfl) t.fail("dt", "give either a fixed step 'dt' or a CFL number 'cfl' (with 'dt_max')");
  if (fixed) {
    s.dt = t.positive("dt");
    if (s.dt > s.end) t.fail("dt", fmt::format("step {} s is longer than the run ({} s)", s.dt, s.end));
  } else {
    s.adaptive = true;
    s.cfl = t.positive("cfl");
    if (s.cfl > 1.0) t.fail("cfl", fmt::format("must be <= 1 (got {})", s.cfl));
    s.dt_max = t.positive("dt_max");
  }
  s.dt_min = t.number("dt_min", 0.0);
  if (s.dt_min < 0.0) t.fail("dt_min", "must be >= 0");
  if (s.adaptive && s.dt_min >= s.dt_max) t.fail("dt_min", "must be smaller than dt_max");
  s.settle_until = t.number("settle_until", 0.0);
  if (!(s.settle_until >= 0.0 && s.settle_until < s.end)) {
    t.fail("settle_until", fmt::format("must be in [0, end) s (got {}, end {} s)", s.settle_until, s.end));
  }
  if (t.has("settle_damping_time")) {
    if (s.settle_until == 0.0) t.fail("settle_damping_time", "has no effect without 'settle_until'");
    s.settle_damping_time = t.positive("settle_damping_time");
  }
  t.finish();
}

void read_output(TomlReader& t, OutputSpec& o, double end) {
  o.interval = t.positive("interval");
  if (o.interval > end) t.fail("interval", fmt::format("longer than the run ({} s)", end));
  o.probe_interval = t.number("probe_interval", 0.0);
  if (o.probe_interval < 0.0) t.fail("probe_interval", "must be >= 0 (0: every step)");
  o.vtk = t.boolean("vtk", true);
  t.finish();
}

void read_checkpoint(TomlReader& t, CheckpointSpec& c) {
  const auto steps = t.integer("every_steps", 0);
  if (steps < 0) t.fail("every_steps", "must be >= 0 (0: not by step count)");
  c.every_steps = static_cast<std::size_t>(steps);
  c.every_minutes = t.number("every_minutes", 30.0);
  if (c.every_minutes < 0.0) t.fail("every_minutes", "must be >= 0 (0: not by wall time)");
  t.finish();
}

// `material` and `dem_segments` of a wall or body with `segments` straight parts.
void read_dem_surface(TomlReader& t, int segments, std::string& material, std::vector<int>& chosen) {
  material = t.string("material", "");
  if (!material.empty() && !std::regex_match(material, kName)) {
    t.fail("material", fmt::format("'{}' must be letters, digits, '_' or '-'", material));
  }
  if (t.has("dem_segments")) {
    if (material.empty()) t.fail("dem_segments", "needs a 'material' (the DEM contact material)");
    for (double v : t.numbers("dem_segments")) {
      const int k = static_cast<int>(v);
      if (k != v || k < 0 || k >= segments) {
        t.fail("dem_segments", fmt::format("{} is not a segment index in [0, {})", v, segments));
      }
      chosen.push_back(k);
    }
  }
}

// [y_min, y_max] of a 3D wall or fluid region drawn as an x-z profile extruded along y.
Vec<2> read_y_range(TomlReader& t) {
  const Vec<2> y = t.vec<2>("y_range");
  if (!(y[1] > y[0])) t.fail("y_range", fmt::format("must be [y_min, y_max] with y_max > y_min (got [{}, {}])", y[0], y[1]));
  return y;
}

template <int D>
WallSpec<D> read_wall(TomlReader& t, std::set<std::string>& names, std::size_t index) {
  WallSpec<D> w;
  w.name = read_name(t, fmt::format("wall{}", index), names);
  const std::string type = t.choice("type", {"polyline", "box_tank"}, D == 2 ? "polyline" : "box_tank");
  if (type == "polyline") {
    w.type = WallSpec<D>::Type::Polyline;
    w.closed = t.boolean("closed", false);
    w.fluid_left = t.choice("fluid_side", {"left", "right"}, "left") == "left";
    std::vector<Vec<2>> pts;
    if constexpr (D == 2) {
      w.points = t.points<2>("points", 2);
      pts = w.points;
    } else {
      w.profile = pts = t.points<2>("points", 2);
      w.y_range = read_y_range(t);
    }
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
      if ((pts[k + 1] - pts[k]).norm() < 1e-12) {
        t.fail("points", fmt::format("points {} and {} coincide", k, k + 1));
      }
    }
    if (w.closed && pts.size() < 3) t.fail("points", "a closed wall needs at least 3 points");
  } else {
    w.type = WallSpec<D>::Type::BoxTank;
    w.min = t.vec<D>("min");
    w.max = t.vec<D>("max");
    for (int d = 0; d < D; ++d) {
      if (!(w.max[d] > w.min[d])) t.fail("max", fmt::format("must exceed min in every axis (axis {})", d));
    }
  }
  const long long layers = t.integer("layers", 0);
  if (layers < 0 || layers > 10) t.fail("layers", fmt::format("must be in [0, 10] (got {})", layers));
  w.layers = static_cast<int>(layers);
  read_dem_surface(t, wall_segment_count(w), w.material, w.dem_segments);
  if (t.has("segment_materials")) {
    if (!w.material.empty()) t.fail("segment_materials", "give either 'material' (with 'dem_segments') or 'segment_materials', not both");
    const int segments = wall_segment_count(w);
    w.segment_materials = t.strings("segment_materials");
    if (static_cast<int>(w.segment_materials.size()) != segments) {
      t.fail("segment_materials", fmt::format("needs one material per segment ({}; \"\" for none), got {}", segments,
                                              w.segment_materials.size()));
    }
    bool any = false;
    for (const auto& m : w.segment_materials) {
      if (!m.empty() && !std::regex_match(m, kName)) {
        t.fail("segment_materials", fmt::format("'{}' must be letters, digits, '_' or '-'", m));
      }
      any = any || !m.empty();
    }
    if (!any) t.fail("segment_materials", "names no material (leave the key out for a wall without DEM)");
  }
  t.finish();
  return w;
}

template <int D>
FluidRegionSpec<D> read_region(TomlReader& t, std::set<std::string>& names, std::size_t index) {
  FluidRegionSpec<D> r;
  r.name = read_name(t, fmt::format("fluid{}", index), names);
  const std::string type = t.choice("type", {"box", "polygon"}, t.has("polygon") ? "polygon" : "box");
  if (type == "polygon") {
    r.type = FluidRegionSpec<D>::Type::Polygon;
    const auto poly = t.points<2>("polygon", 3);
    if (std::abs(polygon_area(poly)) < 1e-12) t.fail("polygon", "has zero area");
    if constexpr (D == 2) {
      r.polygon = poly;
      r.min = r.max = poly[0];
      for (const auto& p : poly) {
        r.min = r.min.cwiseMin(p);
        r.max = r.max.cwiseMax(p);
      }
    } else {
      r.profile = poly;
      r.y_range = read_y_range(t);
      Vec<2> lo = poly[0], hi = poly[0];
      for (const auto& p : poly) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      r.min = Vec<3>(lo[0], r.y_range[0], lo[1]);
      r.max = Vec<3>(hi[0], r.y_range[1], hi[1]);
    }
  } else {
    r.type = FluidRegionSpec<D>::Type::Box;
    r.min = t.vec<D>("min");
    r.max = t.vec<D>("max");
    for (int d = 0; d < D; ++d) {
      if (!(r.max[d] > r.min[d])) t.fail("max", fmt::format("must exceed min in every axis (axis {})", d));
    }
  }
  r.velocity = t.vec<D>("velocity", Vec<D>::Zero());
  t.finish();
  return r;
}

template <int D>
ProbeSpec<D> read_probe(TomlReader& t, std::set<std::string>& names, std::size_t index, const MpsParameters<D>& mps,
                        const std::vector<WallSpec<D>>& walls) {
  const double l0 = mps.spacing, re = mps.w_density.re;
  ProbeSpec<D> p;
  p.name = read_name(t, fmt::format("probe{}", index), names);
  const std::string type =
      t.choice("type", {"pressure", "wave_gauge", "surge_front", "velocity", "wall_force", "run_up"}, "pressure");
  if (type == "pressure" || type == "velocity") {
    p.type = type == "pressure" ? ProbeSpec<D>::Type::Pressure : ProbeSpec<D>::Type::Velocity;
    p.position = t.vec<D>("position");
    p.radius = t.positive("radius", re);
  } else if (type == "wall_force" || type == "run_up") {
    p.type = type == "wall_force" ? ProbeSpec<D>::Type::WallForce : ProbeSpec<D>::Type::RunUp;
    if (p.type == ProbeSpec<D>::Type::RunUp) {
      p.radius = t.positive("reach", 1.5 * l0);
      p.surface_offset = 0.5 * l0;
    }
    const std::string wall = t.string("wall");
    std::vector<std::string> known;
    for (std::size_t w = 0; w < walls.size(); ++w) {
      if (walls[w].name == wall) p.wall = static_cast<int>(w);
      known.push_back(fmt::format("'{}'", walls[w].name));
    }
    if (p.wall < 0) t.fail("wall", fmt::format("no wall is named '{}' (walls: {})", wall, fmt::join(known, ", ")));
    if (t.has("min") != t.has("max")) t.fail(t.has("min") ? "max" : "min", "is required with the other corner of the box");
    if (t.has("min")) {
      p.in_box = true;
      p.box_min = t.vec<D>("min");
      p.box_max = t.vec<D>("max");
      if (!(p.box_max.array() > p.box_min.array()).all()) t.fail("max", "must exceed min in every component");
    }
  } else if (type == "wave_gauge") {
    p.type = ProbeSpec<D>::Type::WaveGauge;
    if constexpr (D == 2) {
      p.position = Vec<D>(t.number("x"), 0.0);
    } else {
      const Vec<2> h = t.vec<2>("position");
      p.position = Vec<D>(h[0], h[1], 0.0);
    }
    const std::string method = t.choice("method", {"number_density", "highest_particle"}, "number_density");
    if (method == "highest_particle") {
      if (t.has("radius")) t.fail("radius", "belongs to method = \"number_density\"; this gauge takes half_width");
      p.radius = t.positive("half_width", l0);
      p.surface_offset = 0.5 * l0;
    } else {
      if (t.has("half_width")) t.fail("half_width", "belongs to method = \"highest_particle\"; this gauge takes radius");
      p.radius = t.positive("radius", 3.0 * l0);
      const double volume = mps.particle_volume();
      p.surface_density = 0.5 * Kernel{p.radius}.integral<D>() / volume;
      // A lone particle's own weight, w(0), must stay below the threshold or spray reads as water.
      const double smallest = std::pow(2.0 * Kernel{1.0}(0.0) * volume / Kernel{1.0}.integral<D>(), 1.0 / D);
      if (p.radius <= smallest)
        t.fail("radius", fmt::format("must exceed {:.3g} m ({:.3g} l0): below it a lone particle's own weight reaches "
                                     "half the bulk's number density and spray reads as water", smallest, smallest / l0));
    }
  } else {
    p.type = ProbeSpec<D>::Type::SurgeFront;
    Vec<D> e = Vec<D>::Zero();
    e[0] = 1.0;
    p.direction = t.vec<D>("direction", e);
    if (p.direction.norm() < 1e-12) t.fail("direction", "must be a non-zero vector");
    p.direction.normalize();
    p.surface_offset = 0.5 * l0;
  }
  t.finish();
  return p;
}

template <int D>
PrescribedMotion<D> read_motion(TomlReader& t) {
  PrescribedMotion<D> m;
  if (!t.has("type")) t.fail("type", "is required: \"sine\" (a piston) or \"lncosh\" (a slide's law of motion)");
  const std::string type = t.choice("type", {"sine", "lncosh"}, "sine");
  const Vec<D> dir = t.vec<D>("direction");
  if (!(dir.norm() > 1e-12)) t.fail("direction", "must be a non-zero vector");
  m.direction = dir.normalized();
  if (type == "sine") {
    m.type = PrescribedMotion<D>::Type::Sine;
    m.amplitude = t.positive("amplitude");
    m.period = t.positive("period");
    m.ramp = t.number("ramp", 0.0);
    if (!(m.ramp >= 0.0 && m.ramp <= 1e6)) t.fail("ramp", fmt::format("must be in [0, 1e6] s (got {})", m.ramp));
  } else {
    m.type = PrescribedMotion<D>::Type::LnCosh;
    m.terminal_speed = t.positive("terminal_speed");
    m.initial_acceleration = t.positive("initial_acceleration");
  }
  t.finish();
  return m;
}

template <int D>
BodySpec<D> read_body(TomlReader& t, std::set<std::string>& names, std::size_t index) {
  BodySpec<D> b;
  b.name = read_name(t, fmt::format("body{}", index), names);
  const std::string shape = t.choice("shape", {"polygon", "box", "mound"}, D == 2 ? "polygon" : "box");
  int segments = 0;
  auto read_rotation = [&] {
    if (t.has("rotation_angle")) {
      const double deg = t.number("rotation_angle");
      if (!(std::abs(deg) <= 360.0)) t.fail("rotation_angle", fmt::format("must be in [-360, 360] degrees (got {})", deg));
      b.rotation_angle = deg * std::acos(-1.0) / 180.0;
    }
    if constexpr (D == 3) {
      if (t.has("rotation_axis")) {
        if (!t.has("rotation_angle")) t.fail("rotation_axis", "needs a 'rotation_angle' (degrees)");
        const Vec<3> a = t.vec<3>("rotation_axis");
        if (a.norm() < 1e-12) t.fail("rotation_axis", "must be a non-zero vector");
        b.rotation_axis = a.normalized();
      }
    }
  };
  if (shape == "polygon") {
    b.shape = BodySpec<D>::Shape::Polygon;
    const auto poly = t.points<2>("polygon", 3);
    const double a = polygon_area(poly);
    if (std::abs(a) < 1e-12) t.fail("polygon", "has zero area");
    // Convex: every turn has the sign of the area (the dummy layers are inward offsets).
    for (std::size_t k = 0; k < poly.size(); ++k) {
      const Vec<2> e1 = poly[(k + 1) % poly.size()] - poly[k];
      const Vec<2> e2 = poly[(k + 2) % poly.size()] - poly[(k + 1) % poly.size()];
      if (cross(e1, e2) * a < -1e-12) t.fail("polygon", fmt::format("must be convex (turns the wrong way at point {})", (k + 1) % poly.size()));
      if (e1.norm() < 1e-12) t.fail("polygon", fmt::format("points {} and {} coincide", k, (k + 1) % poly.size()));
    }
    segments = static_cast<int>(poly.size());
    if constexpr (D == 2) {
      b.polygon = poly;
    } else {
      b.profile = poly;
      b.y_range = read_y_range(t);
      segments += 2;  // the two end faces, at y_min and y_max
    }
  } else if (shape == "mound") {
    if (D == 2) t.fail("shape", "'mound' is a 3D shape (in 2D draw its section as a 'polygon')");
    b.shape = BodySpec<D>::Shape::Mound;
    b.base_centre = t.vec<D>("base_centre");
    b.mound.length = t.positive("length");
    b.mound.width = t.positive("width");
    b.mound.thickness = t.positive("thickness");
    b.mound.truncation = t.number("truncation", 0.717);
    if (!(b.mound.truncation >= 0.05 && b.mound.truncation <= 0.95)) {
      t.fail("truncation", fmt::format("must be in [0.05, 0.95] (got {})", b.mound.truncation));
    }
    b.mound.half = t.boolean("symmetry_half", false);
    segments = 2;  // the base and the top
    read_rotation();
  } else {
    b.shape = BodySpec<D>::Shape::Box;
    b.min = t.vec<D>("min");
    b.max = t.vec<D>("max");
    for (int d = 0; d < D; ++d) {
      if (!(b.max[d] > b.min[d])) t.fail("max", fmt::format("must exceed min in every axis (axis {})", d));
    }
    segments = 2 * D;
    read_rotation();
  }
  const bool has_density = t.has("density"), has_mass = t.has("mass");
  if (has_density == has_mass) t.fail("density", "give either 'density' (kg/m^3) or 'mass' (kg, per metre in 2D)");
  if (has_density) b.density = t.positive("density");
  if (has_mass) b.mass = t.positive("mass");
  b.velocity = t.vec<D>("velocity", Vec<D>::Zero());
  if constexpr (D == 2) {
    b.angular_velocity = t.number("angular_velocity", 0.0);
  } else {
    b.angular_velocity = t.vec<3>("angular_velocity", Vec<3>::Zero());
  }
  if (t.has("fixed")) {
    // Strings: "x", "y", "z" (translations), "rx", "ry", "rz" or "rotation" (all rotations).
    const auto list = t.strings("fixed");
    for (const auto& f : list) {
      bool ok = false;
      for (int d = 0; d < D; ++d) {
        if (f == std::string(1, "xyz"[d])) b.fixed_translation[d] = ok = true;
      }
      if (f == "rotation") {
        b.fixed_rotation.fill(true);
        ok = true;
      }
      for (int d = 0; d < AngularTraits<D>::dofs; ++d) {
        const std::string rn = D == 2 ? "rz" : std::string("r") + "xyz"[d];
        if (f == rn) b.fixed_rotation[d] = ok = true;
      }
      if (!ok) t.fail("fixed", fmt::format("'{}' is not one of x, y{}, {}rotation", f, D == 3 ? ", z" : "", D == 3 ? "rx, ry, rz, " : "rz, "));
    }
  }
  read_dem_surface(t, segments, b.material, b.dem_segments);
  const long long layers = t.integer("layers", 0);
  if (layers < 0 || layers > 10) t.fail("layers", fmt::format("must be in [0, 10] (got {})", layers));
  b.layers = static_cast<int>(layers);
  b.added_mass_coefficient = t.number("added_mass_coefficient", 2.0);
  if (!(b.added_mass_coefficient >= 0.0 && b.added_mass_coefficient <= 100.0)) {
    t.fail("added_mass_coefficient", fmt::format("must be in [0, 100] (got {})", b.added_mass_coefficient));
  }
  b.release_time = t.number("release_time", 0.0);
  if (!(b.release_time >= 0.0 && b.release_time <= 1e6)) {
    t.fail("release_time", fmt::format("must be in [0, 1e6] s (got {})", b.release_time));
  }
  if (b.release_time > 0.0 && (b.velocity.norm() > 0.0 || angular_norm(b.angular_velocity) > 0.0)) {
    t.fail("release_time", "a body held until its release starts at rest: remove 'velocity' and 'angular_velocity'");
  }
  if (auto m = t.optional_table("motion")) {
    if (b.velocity.norm() > 0.0 || angular_norm(b.angular_velocity) > 0.0 || t.has("fixed")) {
      m->fail("type", "a body with a prescribed motion moves only as prescribed: remove 'velocity', "
                      "'angular_velocity' and 'fixed'");
    }
    b.motion = read_motion<D>(*m);
  }
  t.finish();
  return b;
}

void read_dem(TomlReader& t, DemSpec& s, double fluid_dt) {
  s.dt = t.positive("dt", 1.0e-6);
  if (fluid_dt > 0.0 && s.dt > fluid_dt) t.fail("dt", fmt::format("the DEM step {} s is longer than the fluid step {} s", s.dt, fluid_dt));
  s.radius = t.positive("radius", 0.5);
  if (s.radius > 2.0) t.fail("radius", fmt::format("must be <= 2 particle spacings (got {})", s.radius));
  s.separate_initial_overlap = t.boolean("separate_initial_overlap", true);
  s.overlap_limit = t.positive("overlap_limit", 1.0);
  auto contacts = t.tables("contacts");
  std::set<std::pair<std::string, std::string>> seen;
  for (auto& c : contacts) {
    DemContactSpec cs;
    const auto mats = c.strings("materials");
    if (mats.size() != 2) c.fail("materials", "expected two material names");
    cs.a = std::min(mats[0], mats[1]);
    cs.b = std::max(mats[0], mats[1]);
    if (!seen.insert({cs.a, cs.b}).second) c.fail("materials", fmt::format("the pair '{}', '{}' is given twice", cs.a, cs.b));
    auto& p = cs.parameters;
    p.stiffness = c.positive("stiffness");
    const bool has_d = c.has("damping"), has_e = c.has("restitution");
    if (has_d == has_e) c.fail("damping", "give either 'damping' (N s/m) or 'restitution' (0..1)");
    if (has_d) {
      p.damping = c.number("damping");
      if (p.damping < 0.0) c.fail("damping", "must be >= 0");
    } else {
      p.restitution = c.number("restitution");
      if (!(p.restitution > 0.0 && p.restitution <= 1.0)) c.fail("restitution", fmt::format("must be in (0, 1] (got {})", p.restitution));
    }
    p.tangential_stiffness = c.positive("tangential_stiffness", p.stiffness);
    p.friction = c.number("friction");
    if (p.friction < 0.0) c.fail("friction", "must be >= 0");
    c.finish();
    s.contacts.push_back(cs);
  }
  t.finish();
}

// The fcc fill fitted to the water's extent: unless the case places the lattice itself, the fluid
// regions' bounding box is cut along each axis into a whole number of the cubic grid's cells (its
// step stretched or shrunk to fit, by less than a step over the extent) and the nodes put at the
// cells' centres, as the square lattice's `(k + 1/2) l0`; n0 and lambda are taken on that lattice.
// So the water starts at n0 and fills the box's volume exactly, with its layers half a step from
// every face of it (an unfitted lattice leaves up to a layer's gap at the far faces, and the water
// slumps into it).
template <int D>
void fit_fcc_fill(CaseSpec<D>& c) {
  if (c.mps.arrangement != FluidArrangement::Fcc || c.lattice_origin_given || c.fluid_regions.empty()) return;
  const double h = fcc_step(c.mps.spacing);
  Vec<D> lo = c.fluid_regions[0].min, hi = c.fluid_regions[0].max;
  for (const auto& r : c.fluid_regions) {
    lo = lo.cwiseMin(r.min);
    hi = hi.cwiseMax(r.max);
  }
  // Each axis takes the whole number of cells just under or just over extent / h; of those 2^D
  // choices the one whose particle volume (2 hx hy hz) is nearest l0^D, because the walls' and
  // the dummies' square lattice has l0^D per particle, and a fill denser or sparser than that makes
  // them read under- or over-full against the fill's n0 (rounding each axis alone: 0.910 l0^3 in a
  // box of 10 spacings, whose floor then read 9 % under-full). Ties: the least stretched.
  const Vec<D> extent = hi - lo;
  double best_volume = std::numeric_limits<double>::infinity(), best_stretch = best_volume;
  for (int choice = 0; choice < (1 << D); ++choice) {
    Vec<D> steps;
    double stretch = 0.0;
    for (int d = 0; d < D; ++d) {
      const double cells = std::max(1.0, (choice >> d & 1) ? std::ceil(extent[d] / h) : std::floor(extent[d] / h));
      steps[d] = extent[d] / cells;
      stretch += std::abs(std::log(steps[d] / h));
    }
    const double volume_error = std::abs(std::log(2.0 * steps.prod() / std::pow(c.mps.spacing, D)));
    if (volume_error < best_volume - 1e-12 || (volume_error < best_volume + 1e-12 && stretch < best_stretch)) {
      best_volume = volume_error;
      best_stretch = stretch;
      c.mps.fcc_steps = steps;
    }
  }
  for (int d = 0; d < D; ++d) c.lattice_origin[d] = lo[d] + 0.5 * c.mps.fcc_steps[d];
  c.mps.finalize();
}

// The walls' bounding box, for the "fluid outside the tank" check.
template <int D>
void check_fluid_inside_walls(const CaseSpec<D>& c) {
  if (c.walls.empty()) return;
  Vec<D> lo = Vec<D>::Constant(1e300), hi = Vec<D>::Constant(-1e300);
  for (const auto& w : c.walls) {
    if (w.type == WallSpec<D>::Type::BoxTank) {
      lo = lo.cwiseMin(w.min);
      hi = hi.cwiseMax(w.max);
    } else {
      for (const auto& p : w.points) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
      if constexpr (D == 3) {
        for (const auto& p : w.profile) {
          lo = lo.cwiseMin(Vec<3>(p[0], w.y_range[0], p[1]));
          hi = hi.cwiseMax(Vec<3>(p[0], w.y_range[1], p[1]));
        }
      }
    }
  }
  const double tol = 1e-9 + 1e-6 * c.mps.spacing;
  for (std::size_t i = 0; i < c.fluid_regions.size(); ++i) {
    const auto& r = c.fluid_regions[i];
    for (int d = 0; d < D - 1; ++d) {  // the top may be open: the vertical axis is not bounded above
      if (r.min[d] < lo[d] - tol || r.max[d] > hi[d] + tol) {
        throw InputError(fmt::format("fluid_regions[{}]", i),
                         fmt::format("fluid lies outside the walls (axis {}: [{}, {}] not inside [{}, {}])",
                                     d, r.min[d], r.max[d], lo[d], hi[d]));
      }
    }
    if (r.min[D - 1] < lo[D - 1] - tol) {
      throw InputError(fmt::format("fluid_regions[{}]", i),
                       fmt::format("fluid lies below the walls ({} < {})", r.min[D - 1], lo[D - 1]));
    }
    // A fluid polygon edge that crosses a wall segment puts fluid on both sides of the wall (3D:
    // in the x-z profile, where the region and the wall overlap in y).
    std::vector<Vec<2>> poly;
    if constexpr (D == 2) {
      poly = r.type == FluidRegionSpec<D>::Type::Polygon
                 ? r.polygon
                 : std::vector<Vec<2>>{r.min, {r.max[0], r.min[1]}, r.max, {r.min[0], r.max[1]}};
    } else {
      poly = r.type == FluidRegionSpec<D>::Type::Polygon
                 ? r.profile
                 : std::vector<Vec<2>>{{r.min[0], r.min[2]}, {r.max[0], r.min[2]}, {r.max[0], r.max[2]}, {r.min[0], r.max[2]}};
    }
    for (std::size_t wi = 0; wi < c.walls.size(); ++wi) {
      const auto& w = c.walls[wi];
      if (w.type != WallSpec<D>::Type::Polyline) continue;
      std::vector<Vec<2>> wp;
      if constexpr (D == 2) {
        wp = w.points;
      } else {
        if (w.y_range[1] <= r.min[1] + tol || w.y_range[0] >= r.max[1] - tol) continue;
        wp = w.profile;
      }
      const std::size_t segs = w.closed ? wp.size() : wp.size() - 1;
      for (std::size_t s = 0; s < segs; ++s) {
        const Vec<2>& a = wp[s];
        const Vec<2>& b = wp[(s + 1) % wp.size()];
        for (std::size_t e = 0; e < poly.size(); ++e) {
          if (segments_cross(a, b, poly[e], poly[(e + 1) % poly.size()])) {
            throw InputError(fmt::format("fluid_regions[{}]", i),
                             fmt::format("fluid region crosses wall '{}' (segment {})", w.name, s));
          }
        }
      }
    }
  }
}

// Water still being brought to rest cannot carry a moving body: each body waits for the settling.
template <int D>
void check_bodies_held_while_settling(const CaseSpec<D>& c) {
  for (std::size_t i = 0; i < c.bodies.size(); ++i) {
    if (c.bodies[i].release_time < c.time.settle_until) {
      throw InputError(fmt::format("bodies[{}].release_time", i),
                       fmt::format("body '{}' would move ({} s) while the water is still damped (time.settle_until {} s): "
                                   "set release_time >= settle_until",
                                   c.bodies[i].name, c.bodies[i].release_time, c.time.settle_until));
    }
  }
}

// Every pair of materials that can touch (body-wall, body-body) needs a [[dem.contacts]] entry,
// and every entry must name materials that exist.
template <int D>
void check_dem_materials(const CaseSpec<D>& c) {
  std::set<std::string> wall_mats, body_mats;
  std::map<std::string, int> bodies_of;  // material -> number of bodies made of it
  for (const auto& w : c.walls)
    for (int k = 0; k < wall_segment_count(w); ++k)
      if (!segment_material(w, k).empty()) wall_mats.insert(segment_material(w, k));
  for (const auto& b : c.bodies)
    if (!b.material.empty()) body_mats.insert(b.material), ++bodies_of[b.material];
  std::set<std::pair<std::string, std::string>> pairs;
  for (std::size_t k = 0; k < c.dem.contacts.size(); ++k) {
    const auto& cs = c.dem.contacts[k];
    for (const auto& m : {cs.a, cs.b}) {
      if (!wall_mats.count(m) && !body_mats.count(m)) {
        throw InputError(fmt::format("dem.contacts[{}].materials", k),
                         fmt::format("no wall or body has material '{}'", m));
      }
    }
    pairs.insert({cs.a, cs.b});
  }
  auto need = [&](const std::string& a, const std::string& b, const std::string& what) {
    if (!pairs.count({std::min(a, b), std::max(a, b)})) {
      throw InputError("dem.contacts", fmt::format("no entry for materials '{}' and '{}' ({})", std::min(a, b), std::max(a, b), what));
    }
  };
  for (const auto& bm : body_mats) {
    for (const auto& wm : wall_mats) need(bm, wm, "a body and a wall");
  }
  // Two bodies of different materials, or two of the same one (a material of one body alone
  // cannot touch itself).
  for (const auto& b1 : body_mats)
    for (const auto& b2 : body_mats)
      if (b1 != b2 || bodies_of[b1] > 1) need(b1, b2, "two bodies");
}

}  // namespace

template <int D>
CaseSpec<D> read_case(const toml::table& root) {
  TomlReader top(root, "");
  CaseSpec<D> c;
  {
    TomlReader t = top.table("case");
    c.name = t.string("name", "case");
    c.description = t.string("description", "");
    t.integer("dimension", D);
    t.finish();
  }
  {
    TomlReader t = top.table("fluid");
    c.mps.density = t.positive("density");
    c.mps.viscosity = t.number("viscosity");
    if (c.mps.viscosity < 0.0) t.fail("viscosity", "must be >= 0 (kinematic, m^2/s)");
    t.finish();
  }
  {
    TomlReader t = top.table("physics");
    c.mps.gravity = t.vec<D>("gravity");
    t.finish();
  }
  {
    TomlReader t = top.table("numerics");
    read_numerics(t, c);
  }
  {
    TomlReader t = top.table("time");
    read_time(t, c.time);
  }
  {
    TomlReader t = top.table("output");
    read_output(t, c.output, c.time.end);
  }
  if (auto ck = top.optional_table("checkpoint")) read_checkpoint(*ck, c.checkpoint);
  c.mps.finalize();
  std::set<std::string> wall_names, region_names, probe_names;
  auto walls = top.tables("walls");
  for (std::size_t i = 0; i < walls.size(); ++i) c.walls.push_back(read_wall<D>(walls[i], wall_names, i));
  if (c.walls.empty()) throw InputError("walls", "at least one [[walls]] entry is required");
  auto regions = top.tables("fluid_regions");
  for (std::size_t i = 0; i < regions.size(); ++i) {
    c.fluid_regions.push_back(read_region<D>(regions[i], region_names, i));
  }
  fit_fcc_fill(c);
  auto probes = top.tables("probes");
  for (std::size_t i = 0; i < probes.size(); ++i) {
    c.probes.push_back(read_probe<D>(probes[i], probe_names, i, c.mps, c.walls));
  }
  auto bodies = top.tables("bodies");
  std::set<std::string> body_names;
  for (std::size_t i = 0; i < bodies.size(); ++i) c.bodies.push_back(read_body<D>(bodies[i], body_names, i));
  if (auto dem = top.optional_table("dem")) read_dem(*dem, c.dem, c.time.adaptive ? c.time.dt_max : c.time.dt);
  top.finish();
  check_fluid_inside_walls(c);
  check_bodies_held_while_settling(c);
  check_dem_materials(c);
  return c;
}

template CaseSpec<2> read_case<2>(const toml::table&);
template CaseSpec<3> read_case<3>(const toml::table&);

}  // namespace mpsdem
