#include "mpsdem/run/runner.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "mpsdem/core/error.hpp"
#include "mpsdem/coupling/simulation.hpp"
#include "mpsdem/io/atomic_file.hpp"
#include "mpsdem/io/csv_series.hpp"
#include "mpsdem/io/vtk_writer.hpp"
#include "mpsdem/probes/probes.hpp"
#include "mpsdem/run/checkpoint.hpp"
#include "mpsdem/version.hpp"

namespace mpsdem {

namespace fs = std::filesystem;

namespace {

// run.json's wall-guard counts by solid: the fixed walls, and each body by name.
template <int D>
nlohmann::json wall_corrections_by_solid(const Simulation<D>& sim, const CaseSpec<D>& spec) {
  const auto& counts = sim.wall_corrections_by_solid();
  nlohmann::json bodies = nlohmann::json::object();
  for (std::size_t b = 0; b < spec.bodies.size(); ++b) {
    bodies[spec.bodies[b].name] = b + 1 < counts.size() ? counts[b + 1] : 0;
  }
  return {{"fixed_walls", counts.empty() ? 0 : counts[0]}, {"bodies", bodies}};
}

void prepare_run_dir(const fs::path& dir, bool overwrite) {
  if (fs::exists(dir)) {
    if (!fs::is_directory(dir)) throw InputError("--out", dir.string() + " exists and is not a folder");
    if (!fs::is_empty(dir)) {
      if (!overwrite) {
        throw InputError("--out", dir.string() + " is not empty (pass --overwrite to replace it)");
      }
      for (const char* sub : {"frames", "probes", "bodies"}) fs::remove_all(dir / sub);
      for (const char* f : {"run.json", "series.pvd", "case.toml", kCheckpointFile, "checkpoint_at_fault.bin"}) {
        fs::remove(dir / f);
      }
    }
  }
  fs::create_directories(dir / "frames");
  fs::create_directories(dir / "probes");
}

// SIGINT / SIGTERM only raise a flag; the time loop checkpoints and stops at the end of the step.
std::atomic<int> g_stop_signal{0};
extern "C" void on_stop_signal(int sig) { g_stop_signal.store(sig); }

class StopSignals {
 public:
  StopSignals() {
    g_stop_signal.store(0);
    old_int_ = std::signal(SIGINT, on_stop_signal);
    old_term_ = std::signal(SIGTERM, on_stop_signal);
  }
  ~StopSignals() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

std::string hms(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--:--";
  const long s = std::lround(seconds);
  return fmt::format("{:02}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
}

// bodies/<name>.csv: pose, velocities and the loads by origin (2D: per metre of width).
template <int D>
std::vector<std::string> body_columns() {
  std::vector<std::string> c;
  const char* ax = "xyz";
  for (int d = 0; d < D; ++d) c.push_back(fmt::format("{}_m", ax[d]));
  if constexpr (D == 2) {
    c.push_back("angle_rad");
  } else {
    for (const char* q : {"qw", "qx", "qy", "qz"}) c.push_back(q);
  }
  for (int d = 0; d < D; ++d) c.push_back(fmt::format("v{}_m_s", ax[d]));
  if constexpr (D == 2) {
    c.push_back("omega_rad_s");
  } else {
    for (int d = 0; d < 3; ++d) c.push_back(fmt::format("omega{}_rad_s", ax[d]));
  }
  for (const char* part : {"pressure", "viscous", "contact_normal", "contact_tangential", "gravity"}) {
    for (int d = 0; d < D; ++d) c.push_back(fmt::format("F{}_{}_N", ax[d], part));
    if constexpr (D == 2) {
      c.push_back(fmt::format("Mz_{}_Nm", part));
    } else {
      for (int d = 0; d < 3; ++d) c.push_back(fmt::format("M{}_{}_Nm", ax[d], part));
    }
  }
  c.push_back("contacts");
  c.push_back("max_overlap_m");
  c.push_back("body_contacts");  // appended last, so that readers by column number keep working
  return c;
}

template <int D>
std::vector<double> body_row(const RigidBody<D>& b, const BodyLoads<D>& l, const DemStats& s) {
  std::vector<double> r;
  for (int d = 0; d < D; ++d) r.push_back(b.state.position[d]);
  if constexpr (D == 2) {
    r.push_back(b.state.orientation);
  } else {
    const auto& q = b.state.orientation;
    for (double v : {q.w(), q.x(), q.y(), q.z()}) r.push_back(v);
  }
  for (int d = 0; d < D; ++d) r.push_back(b.state.velocity[d]);
  if constexpr (D == 2) {
    r.push_back(b.state.omega);
  } else {
    for (int d = 0; d < 3; ++d) r.push_back(b.state.omega[d]);
  }
  for (const Wrench<D>* w : {&l.pressure, &l.viscous, &l.contact_normal, &l.contact_tangential, &l.gravity}) {
    for (int d = 0; d < D; ++d) r.push_back(w->force[d]);
    if constexpr (D == 2) {
      r.push_back(w->moment);
    } else {
      for (int d = 0; d < 3; ++d) r.push_back(w->moment[d]);
    }
  }
  r.push_back(static_cast<double>(s.contacts));
  r.push_back(s.max_overlap);
  r.push_back(static_cast<double>(s.body_contacts));
  return r;
}

template <int D>
class Outputs {
 public:
  Outputs(const Simulation<D>& sim, const fs::path& dir)
      : sim_(sim), dir_(dir), pvd_(dir / "series.pvd"), probes_(sim.scene(), dir / "probes") {
    if (sim.bodies().empty()) return;
    fs::create_directories(dir / "bodies");
    for (const auto& b : sim.bodies()) {
      bodies_.emplace_back(dir / "bodies" / (b.name + ".csv"),
                           std::vector<std::string>{
                               fmt::format("rigid body '{}': mass {:.6g} kg{}; centre of mass, orientation, velocities "
                                           "and loads by origin (contact loads averaged over the DEM sub-steps)",
                                           b.name, b.mass, D == 2 ? " per metre of width" : ""),
                               D == 2 ? "units: m, rad, s, N and N m per metre of width" : "units: m, s, N, N m"},
                           body_columns<D>());
    }
  }

  void frame() {
    if (!sim_.spec().output.vtk) return;
    const std::string name = fmt::format("frames/frame_{:05}.vtp", frames_++);
    write_vtp(dir_ / name, sim_.particles(), sim_.n0(), sim_.time());
    pvd_.add(sim_.time(), name);
    pvd_.write();
  }
  void sample() {
    probes_.sample(sim_.time(), sim_.particles());
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
      bodies_[b].add(sim_.time(), body_row(sim_.bodies()[b], sim_.body_loads()[b], sim_.dem_stats()[b]));
    }
  }
  void flush() const {
    probes_.flush();
    for (const auto& b : bodies_) b.flush();
  }
  // Resume: the rows and frames up to the checkpoint time, as the interrupted run wrote them.
  void resume(double time, const RunProgress& pr) {
    probes_.load_existing(time);
    for (auto& b : bodies_) b.load_existing(time);
    frames_ = pr.frames;
    pvd_.assign(pr.pvd);
  }
  std::size_t frames() const { return frames_; }
  const std::vector<std::pair<double, std::string>>& pvd_entries() const { return pvd_.entries(); }

 private:
  const Simulation<D>& sim_;
  fs::path dir_;
  PvdSeries pvd_;
  ProbeSet<D> probes_;
  std::vector<CsvSeries> bodies_;
  std::size_t frames_ = 0;
};

}  // namespace

template <int D>
RunResult run_case(Scene<D> scene, const RunOptions& opt) {
  if (!opt.resume) {
    prepare_run_dir(opt.out_dir, opt.overwrite);
    write_file_atomic(opt.out_dir / "case.toml", opt.resolved_case);
  }
  const auto counts = scene.counts();
  const int layers = scene.dummy_layers;

  const auto wall_start = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(); };

  Simulation<D> sim(std::move(scene));
  const auto& spec = sim.spec();
  for (const auto& w : sim.warnings()) fmt::print(stderr, "mpsdem: warning: {}\n", w);  // also with -q
  Outputs<D> out(sim, opt.out_dir);
  RunResult result;
  RunProgress pr;
  const double frame_interval = spec.output.interval;
  const double probe_interval = spec.output.probe_interval;
  pr.next_probe = probe_interval;
  if (opt.resume) {
    read_checkpoint(opt.out_dir / kCheckpointFile, sim, pr, opt.resolved_case);
    // Temporary files of a run killed while writing (their complete versions are in place).
    for (const auto& e : fs::recursive_directory_iterator(opt.out_dir)) {
      if (e.is_regular_file() && e.path().extension() == ".tmp") fs::remove(e.path());
    }
    out.resume(sim.time(), pr);
    ++pr.sessions;
    if (opt.progress) {
      fmt::print(stderr, "mpsdem: resuming {} at t = {:.6g} s, step {}\n", opt.out_dir.string(), sim.time(),
                 sim.step_count());
    }
  } else {
    auto t = sim.timer().scope(Phase::Output);
    out.frame();
    out.sample();
  }
  const double prior_wall = pr.wall_seconds;
  const std::size_t first_step = sim.step_count();
  const double first_time = sim.time();
  auto save = [&](const fs::path& file) {
    out.flush();  // the CSV rows on disk must reach the checkpoint's time
    RunProgress now = pr;
    now.frames = out.frames();
    now.pvd = out.pvd_entries();
    now.wall_seconds = prior_wall + wall();
    write_checkpoint(file, sim, now, opt.resolved_case);
  };
  const StopSignals signals;
  const bool tty = isatty(fileno(stderr));
  double last_progress = 0.0, last_checkpoint = 0.0;
  bool stepping = false, due = false;

  try {
    while (!sim.finished()) {
      stepping = true;
      const double dt = sim.next_dt();
      const StepReport r = sim.advance(dt);
      stepping = false;
      sim.remove_escaped_fluid();
      sim.check_state();
      pr.ppe_iterations += r.fluid.solve.iterations;
      pr.ppe_max_iterations = std::max(pr.ppe_max_iterations, r.fluid.solve.iterations);
      pr.dt_min_seen = std::min(pr.dt_min_seen, dt);
      pr.dt_max_seen = std::max(pr.dt_max_seen, dt);
      const double t = sim.time();
      auto timer = sim.timer().scope(Phase::Output);
      if (probe_interval <= 0.0 || t >= pr.next_probe - 0.5 * dt) {
        out.sample();
        if (probe_interval > 0.0) pr.next_probe += probe_interval;
      }
      if (t >= pr.next_frame * frame_interval - 0.5 * dt || sim.finished()) {
        out.frame();
        out.flush();
        while (pr.next_frame * frame_interval <= t + 0.5 * dt) ++pr.next_frame;
      }
      const double w = wall();
      const auto& ck = spec.checkpoint;
      const int sig = g_stop_signal.load();
      const bool stop = sig != 0 || (opt.stop_after_steps > 0 && sim.step_count() - first_step >= opt.stop_after_steps);
      // A checkpoint that is due waits for a step where the solver setup is rebuilt (at most
      // amg_reuse - 1 steps), so that the resumed run is bitwise the uninterrupted one.
      due = due || stop || (ck.every_steps > 0 && sim.step_count() % ck.every_steps == 0) ||
            (ck.every_minutes > 0.0 && w - last_checkpoint >= 60.0 * ck.every_minutes);
      const bool saved = !sim.finished() && due && sim.at_checkpoint_step();
      if (saved) {
        save(opt.out_dir / kCheckpointFile);
        last_checkpoint = w;
        due = false;
      }
      if (opt.progress && (w - last_progress > (tty ? 1.0 : 10.0) || sim.finished())) {
        last_progress = w;
        const double rate = (sim.step_count() - first_step) / std::max(w, 1e-9);
        const double eta = (spec.time.end - t) / std::max(t - first_time, 1e-300) * w;
        fmt::print(stderr, "{}t = {:.4f} / {:.4f} s | step {} | {:.1f} steps/s | dt {:.2e} s | PPE {} it | "
                   "left {}{}",
                   tty ? "\r" : "", t, spec.time.end, sim.step_count(), rate, dt, r.fluid.solve.iterations,
                   hms(eta), tty ? "   " : "\n");
      }
      if (stop && saved) {
        result.interrupted = true;
        result.signal = sig;
        break;
      }
    }
    if (opt.progress && tty) fmt::print(stderr, "\n");
  } catch (const SimulationFault& f) {
    result.ok = false;
    // A fault inside a step (the PPE) comes before the step count moves on; a state check after it.
    const bool within_step = stepping;
    result.fault = fmt::format("{} {} step {} (t = {:.6g} s): {}", f.kind(), within_step ? "in" : "after",
                               sim.step_count() + (within_step ? 1 : 0), sim.time(), f.what());
    if (opt.progress && tty) fmt::print(stderr, "\n");
    try {
      out.frame();  // the state that failed, for inspection
      save(opt.out_dir / "checkpoint_at_fault.bin");
    } catch (const std::exception&) {
    }
  }
  out.flush();

  result.steps = sim.step_count();
  result.time = sim.time();
  result.wall_seconds = prior_wall + wall();
  result.wall_corrections = sim.wall_corrections();

  nlohmann::json j;
  j["program"] = {{"name", "mpsdem"}, {"version", kVersion}, {"git", kGitDescribe}};
  j["case"] = {{"name", spec.name}, {"file", opt.case_path}, {"dimension", D}};
  j["status"] = !result.ok ? "failed" : result.interrupted ? "interrupted" : "completed";
  if (result.interrupted) j["resume"] = "mpsdem resume " + opt.out_dir.string();
  j["sessions"] = pr.sessions;
  if (!result.ok) j["fault"] = result.fault;
  j["particles"] = {{"fluid", counts.fluid}, {"wall", counts.wall}, {"dummy", counts.dummy},
                    {"total", counts.total()}, {"fluid_at_end", sim.particles().fluid_count()},
                    {"fluid_removed", sim.removed_fluid()},
                    {"wall_corrections", sim.wall_corrections()},
                    {"wall_corrections_by_solid", wall_corrections_by_solid(sim, spec)},
                    {"dummy_layers", layers}};
  j["steps"] = result.steps;
  j["simulated_time_s"] = result.time;
  j["wall_time_s"] = result.wall_seconds;
  j["threads"] = omp_get_max_threads();
  const auto& m = spec.mps;
  j["mps"] = {{"spacing_m", m.spacing}, {"re_density", m.re_density}, {"re_laplacian", m.re_laplacian},
              {"n0", m.density_constants.n0}, {"n0_laplacian", m.laplacian_constants.n0},
              {"lambda_m2", m.laplacian_constants.lambda}, {"f0", m.density_constants.f0},
              {"gamma", m.gamma}, {"gamma_speed_m_s", m.gamma_speed},
              {"expansion_weight", m.expansion_weight},
              {"gradient_correction", gradient_correction_name(m.gradient_correction)},
              {"wall_pairs", m.normal_wall_pairs ? "normal" : "offset"},
              {"near_surface_gradient", m.plain_gradient_near_surface ? "plain" : "corrected"},
              {"initial_arrangement", arrangement_name(m.arrangement)},
              {"surface_pressure", m.surface_pressure_hydrostatic ? "hydrostatic" : "zero"}};
  j["solver"] = {{"name", m.pressure_solver}, {"tolerance", m.solver_tolerance},
                 {"amg_reuse", m.amg_reuse},
                 {"amg_matrix", m.amg_on_sparsified ? "sparsified" : "compact"},
                 {"iterations_total", pr.ppe_iterations},
                 {"iterations_mean", result.steps ? double(pr.ppe_iterations) / double(result.steps) : 0.0},
                 {"iterations_max", pr.ppe_max_iterations}};
  j["time_step"] = {{"adaptive", spec.time.adaptive}, {"min_s", result.steps ? pr.dt_min_seen : 0.0},
                    {"max_s", pr.dt_max_seen}};
  j["settling"] = {{"until_s", spec.time.settle_until}, {"damping_time_s", spec.time.settle_damping_time}};
  j["neighbor_builds"] = sim.neighbors().builds();
  j["warnings"] = sim.warnings();
  nlohmann::json bodies = nlohmann::json::array();
  for (std::size_t b = 0; b < sim.bodies().size(); ++b) {
    const auto& body = sim.bodies()[b];
    nlohmann::json inertia;  // about the centre of mass: 2D a number (per metre), 3D the body-frame tensor by rows
    if constexpr (D == 2) {
      inertia = body.inertia;
    } else {
      inertia = std::vector<double>(body.inertia.data(), body.inertia.data() + 9);
    }
    bodies.push_back({{"name", body.name}, {"mass_kg", body.mass}, {"volume_m3", body.volume}, {"inertia_kg_m2", inertia},
                      {"particles", body.end - body.begin},
                      {"dem_particles", sim.scene().dem_particles(b)},
                      {"initial_shift_m", std::vector<double>(sim.scene().initial_shift[b].data(),
                                                              sim.scene().initial_shift[b].data() + D)}});
  }
  j["bodies"] = bodies;
  nlohmann::json phases;
  for (int p = 0; p < static_cast<int>(Phase::Count); ++p) {
    phases[std::string(kPhaseNames[p])] = sim.timer().seconds(static_cast<Phase>(p));
  }
  j["phase_seconds"] = phases;
  j["resolved_case"] = opt.resolved_case;
  write_file_atomic(opt.out_dir / "run.json", j.dump(2) + "\n");
  return result;
}

template RunResult run_case<2>(Scene<2>, const RunOptions&);
template RunResult run_case<3>(Scene<3>, const RunOptions&);

}  // namespace mpsdem
