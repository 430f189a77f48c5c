#pragma once
// The run driver: a run folder, the time loop with output scheduling, progress, run.json, and what
// happens when the numerics fail (a message, a last frame, a non-zero exit status).
#include <filesystem>
#include <string>

#include "mpsdem/setup/scene.hpp"

namespace mpsdem {

struct RunOptions {
  std::filesystem::path out_dir;
  std::string case_path;
  std::string resolved_case;  // the case as TOML after --set, copied into the run folder
  bool overwrite = false;
  bool progress = true;
  bool resume = false;               // continue the run in out_dir from its checkpoint
  std::size_t stop_after_steps = 0;  // > 0: stop with a checkpoint after so many steps (staged runs)
};

struct RunResult {
  bool ok = true;
  bool interrupted = false;  // stopped with a checkpoint (a signal or stop_after_steps); resumable
  int signal = 0;            // the signal that stopped it, 0 if none
  std::string fault;  // empty when ok
  std::size_t steps = 0;
  double time = 0.0;
  double wall_seconds = 0.0;
  std::size_t wall_corrections = 0;  // fluid particles the wall guard put back, over the whole run
};

// Creates out_dir (refusing a non-empty one unless overwrite) and runs the case to its end time,
// writing checkpoints as the case asks and on SIGINT / SIGTERM (then it stops, resumable). With
// options.resume, continues the run in out_dir from its checkpoint instead.
template <int D>
RunResult run_case(Scene<D> scene, const RunOptions& options);

}  // namespace mpsdem
