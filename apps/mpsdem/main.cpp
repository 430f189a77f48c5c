// mpsdem: the command line. `run` a case into a folder, `check` a case without running it.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <omp.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "mpsdem/core/error.hpp"
#include "mpsdem/probes/probes.hpp"
#include "mpsdem/run/runner.hpp"
#include "mpsdem/setup/read_case.hpp"
#include "mpsdem/setup/lattice_fit.hpp"
#include "mpsdem/setup/scene.hpp"
#include "mpsdem/version.hpp"

namespace {

using namespace mpsdem;

std::string to_toml(const toml::table& t) {
  std::ostringstream s;
  s << t << "\n";
  return s.str();
}

template <int D>
void print_summary(const Scene<D>& scene) {
  const auto& c = scene.spec;
  const auto& m = c.mps;
  const auto n = scene.counts();
  fmt::print("case        {} ({}D){}\n", c.name, D, c.description.empty() ? "" : ": " + c.description);
  fmt::print("particles   {} fluid, {} wall, {} dummy ({} dummy layers), {} in all\n", n.fluid, n.wall,
             n.dummy, scene.dummy_layers, n.total());
  fmt::print("spacing     l0 = {} m\n", m.spacing);
  if (m.arrangement == FluidArrangement::Fcc) {
    fmt::print("lattice     fcc, grid steps ({:.4f}) l0 (undistorted {:.4f}){}\n",
               fmt::join(m.fluid_grid_steps() / m.spacing, ", "),
               fcc_step(m.spacing) / m.spacing, c.lattice_origin_given ? "" : ", fitted to the water's extent");
  } else if (m.arrangement == FluidArrangement::Hexagonal) {
    fmt::print("lattice     hexagonal\n");
  }
  fmt::print("kernel      re = {} l0 (density, gradient): n0 = {:.6g}, |F0| = {:.4g}\n", m.re_density,
             m.density_constants.n0, m.density_constants.f0);
  fmt::print("            re = {} l0 (Laplacian): n0 = {:.6g}, lambda = {:.6g} m^2 ({:.4g} l0^2)\n",
             m.re_laplacian, m.laplacian_constants.n0, m.laplacian_constants.lambda,
             m.laplacian_constants.lambda / (m.spacing * m.spacing));
  fmt::print("PPE         gamma = {}, solver {} (tolerance {:.1e}), negative pressure {}\n", m.gamma,
             m.pressure_solver, m.solver_tolerance, m.clamp_negative_pressure ? "clamped to 0"
             : m.tensile_control ? "kept (tensile control)" : "kept");
  if (m.gamma_speed > 0.0) {
    const double dt = c.time.adaptive ? c.time.dt_max : c.time.dt;
    fmt::print("            gamma_speed = {} m/s: gamma holds at dt = {:.3g} s, {:.3g} at dt = {:.3g} s\n", m.gamma_speed,
               m.spacing / m.gamma_speed, m.gamma_at(dt), dt);
  }
  if (m.expansion_weight != 1.0 || m.surface_pressure_hydrostatic) {
    fmt::print("            density term where n < n0 weighted {} (1 = the paper's); free-surface pressure {}\n",
               m.expansion_weight, m.surface_pressure_hydrostatic ? "hydrostatic (at the surface)" : "0 (the paper's)");
  }
  if (m.gradient_correction != GradientCorrection::None) {
    const bool pairs = m.gradient_correction == GradientCorrection::MomentMatrixPairs;
    fmt::print("            {} (the paper's eq. 4: none){}{}{}\n",
               pairs ? "gradient and divergence corrected pair by pair, K = (C_i + C_j) / 2, C = M^-1"
                     : "gradient corrected by the moment matrix, C = M^-1",
               m.normal_wall_pairs ? "; fluid-solid pairs along the solid's normal" : "",
               m.plain_gradient_near_surface ? "; eq. 4 uncorrected on the free surface and beside it" : "",
               D == 3 ? "; 3D: see the run's warning" : "");
  }
  if (m.arrangement == FluidArrangement::Hexagonal) {
    fmt::print("            the water starts on a hexagonal lattice (the paper's: square)\n");
  }
  if (c.time.adaptive) {
    fmt::print("time        end {} s, CFL {} with dt <= {} s\n", c.time.end, c.time.cfl, c.time.dt_max);
  } else {
    fmt::print("time        end {} s, dt = {} s ({} steps)\n", c.time.end, c.time.dt,
               static_cast<long>(std::ceil(c.time.end / c.time.dt - 1e-9)));
  }
  if (c.time.settle_until > 0.0) {
    fmt::print("            the water brought to rest until {} s (velocities decay in {} s)\n", c.time.settle_until,
               c.time.settle_damping_time);
  }
  fmt::print("output      frames every {} s, {} probes\n", c.output.interval, c.probes.size());
  for (const auto& p : c.probes) fmt::print("probe       {}\n", describe_probe(scene, p));
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const auto& body = scene.bodies[b];
    fmt::print("body        '{}': mass {:.6g} kg{}, {} particles, {} DEM particles, centre of mass ({:.6g})\n",
               body.name, body.mass, D == 2 ? " per metre" : "", body.end - body.begin, scene.dem_particles(b),
               fmt::join(body.state.position, ", "));
    if (c.bodies[b].release_time > 0.0) fmt::print("            held at rest until t = {} s\n", c.bodies[b].release_time);
    const auto& motion = c.bodies[b].motion;
    if (motion.type == PrescribedMotion<D>::Type::Sine) {
      fmt::print("            prescribed: sine along ({:.4g}), amplitude {} m, period {} s, ramp {} s\n",
                 fmt::join(motion.direction, ", "), motion.amplitude, motion.period, motion.ramp);
    } else if (motion.type == PrescribedMotion<D>::Type::LnCosh) {
      fmt::print("            prescribed: ln cosh along ({:.4g}), terminal speed {} m/s, initial acceleration {} m/s^2\n",
                 fmt::join(motion.direction, ", "), motion.terminal_speed, motion.initial_acceleration);
    }
    if (scene.initial_shift[b].norm() > 0.0) {
      fmt::print("            moved out of contact overlap by ({:.4g}) m\n", fmt::join(scene.initial_shift[b], ", "));
    }
  }
  if (!scene.bodies.empty() && !scene.dem.empty()) {
    std::size_t on_walls = 0;
    for (const auto& pn : scene.dem.panels()) on_walls += pn.body < 0;
    fmt::print("DEM         dt = {} s, radius {} l0, {} wall panels, {} body face panels\n", c.dem.dt, c.dem.radius, on_walls,
               scene.dem.panels().size() - on_walls);
    // Per wall, its panels by segment and material (see kPartsPerOwner).
    for (std::size_t w = 0; w < c.walls.size(); ++w) {
      std::map<std::pair<int, int>, std::size_t> count;  // (segment, material) -> panels
      for (const auto& pn : scene.dem.panels()) {
        if (pn.body < 0 && pn.surface / kPartsPerOwner == w) ++count[{static_cast<int>(pn.surface % kPartsPerOwner), pn.material}];
      }
      if (count.empty()) continue;
      std::vector<std::string> parts;
      for (const auto& [key, k] : count) parts.push_back(fmt::format("{} {} ({})", key.first, scene.dem.material_name(key.second), k));
      fmt::print("            wall '{}': segment material (panels): {}\n", c.walls[w].name, fmt::join(parts, ", "));
    }
  }
}

template <int D>
int run_dim(const toml::table& root, const std::string& command, const RunOptions& opt) {
  // run and resume share everything but the run folder's preparation (RunOptions::resume).
  const CaseSpec<D> spec = read_case<D>(root);
  Scene<D> scene = build_scene(spec);
  const std::vector<std::string> warnings = lattice_fit_warnings(scene);
  if (command == "check") {
    print_summary(scene);
    for (const auto& w : warnings) fmt::print("warning     {}\n", w);
    return 0;
  }
  if (!opt.resume) {
    for (const auto& w : warnings) fmt::print(stderr, "mpsdem: warning: {}\n", w);
  }
  if (opt.progress) print_summary(scene);
  const RunResult r = run_case(std::move(scene), opt);
  if (!r.ok) {
    fmt::print(stderr,
               "mpsdem: run stopped: {}\n  the last state is in {}/frames and {}/checkpoint_at_fault.bin, details "
               "in {}/run.json\n",
               r.fault, opt.out_dir.string(), opt.out_dir.string(), opt.out_dir.string());
    return 3;
  }
  if (r.interrupted) {
    fmt::print(stderr, "mpsdem: {} at t = {:.6g} s (step {}) with a checkpoint; continue with: mpsdem resume {}\n",
               r.signal ? fmt::format("stopped by signal {}", r.signal) : std::string("stopped as asked"), r.time,
               r.steps, opt.out_dir.string());
    return r.signal ? 128 + r.signal : 0;
  }
  fmt::print("done: {} steps to t = {:.6g} s in {:.1f} s of wall time; results in {}\n", r.steps, r.time,
             r.wall_seconds, opt.out_dir.string());
  if (r.wall_corrections > 0) {
    fmt::print("wall guard: {} fluid particles put back out of walls (by solid: run.json "
               "particles.wall_corrections_by_solid; where: put_back in the frames)\n",
               r.wall_corrections);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mpsdem: MPS-DEM solver for tsunamis made by rigid landslides"};
  app.set_version_flag("--version", std::string(kVersion) + " (" + kGitDescribe + ")");
  app.require_subcommand(1);

  std::string case_path, out_dir;
  std::vector<std::string> sets;
  int threads = 0;
  std::size_t stop_after = 0;
  bool overwrite = false, quiet = false;

  auto* run = app.add_subcommand("run", "run a case into a run folder");
  run->add_option("case", case_path, "case file (TOML)")->required();
  run->add_option("--out,-o", out_dir, "run folder to create")->required();
  run->add_option("--set", sets, "override a case key: key=value (repeatable)");
  run->add_option("--threads,-j", threads, "OpenMP threads (default: all cores)");
  run->add_flag("--overwrite", overwrite, "replace the contents of a non-empty run folder");
  run->add_flag("--quiet,-q", quiet, "no summary or progress lines");
  run->add_option("--stop-after", stop_after, "stop with a checkpoint after this many steps (resume later)");

  auto* resume = app.add_subcommand("resume", "continue a run from the checkpoint in its run folder");
  resume->add_option("dir", out_dir, "run folder written by `mpsdem run`")->required();
  resume->add_option("--threads,-j", threads, "OpenMP threads (default: all cores)");
  resume->add_flag("--quiet,-q", quiet, "no summary or progress lines");
  resume->add_option("--stop-after", stop_after, "stop again with a checkpoint after this many steps");

  auto* check = app.add_subcommand("check", "validate a case and print its summary without running");
  check->add_option("case", case_path, "case file (TOML)")->required();
  check->add_option("--set", sets, "override a case key: key=value (repeatable)");

  CLI11_PARSE(app, argc, argv);
  if (threads > 0) omp_set_num_threads(threads);
  const std::string command = run->parsed() ? "run" : resume->parsed() ? "resume" : "check";

  try {
    RunOptions opt;
    std::string resolved;
    if (command == "resume") {
      // The run folder's own case.toml is the case, exactly as the interrupted run resolved it.
      case_path = (std::filesystem::path(out_dir) / "case.toml").string();
      std::ifstream in(case_path, std::ios::binary);
      if (!in) throw InputError(out_dir, "not a run folder (no case.toml)");
      std::ostringstream text;
      text << in.rdbuf();
      resolved = text.str();
      opt.resume = true;
    }
    toml::table root = parse_case_file(case_path);
    apply_overrides(root, sets);
    opt.out_dir = out_dir;
    opt.case_path = case_path;
    opt.resolved_case = command == "resume" ? resolved : to_toml(root);
    opt.overwrite = overwrite;
    opt.progress = !quiet;
    opt.stop_after_steps = stop_after;
    const int dim = case_dimension(root);
    return dim == 2 ? run_dim<2>(root, command, opt) : run_dim<3>(root, command, opt);
  } catch (const InputError& e) {
    fmt::print(stderr, "mpsdem: error in {}: {}\n", case_path, e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "mpsdem: error: {}\n", e.what());
    return 1;
  }
}
