#pragma once
// The checkpoint file of a run folder (checkpoint.bin): the simulation's complete state plus the
// runner's own (output counters, frames listed in the .pvd, statistics), with the resolved case
// it belongs to. Written atomically, so a run killed while writing keeps the previous one.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "mpsdem/coupling/simulation.hpp"

namespace mpsdem {

struct RunProgress {
  std::uint64_t next_frame = 1;   // index of the next VTK frame time (interval multiples)
  double next_probe = 0.0;        // time of the next probe row
  std::uint64_t frames = 0;       // frames written
  std::int64_t ppe_iterations = 0;
  std::int32_t ppe_max_iterations = 0;
  double dt_min_seen = 1e300, dt_max_seen = 0.0;
  double wall_seconds = 0.0;      // of the sessions before this one
  std::uint64_t sessions = 1;     // 1 + number of resumes
  std::vector<std::pair<double, std::string>> pvd;  // the frames of series.pvd
};

inline const char* kCheckpointFile = "checkpoint.bin";

template <int D>
void write_checkpoint(const std::filesystem::path& file, const Simulation<D>& sim, const RunProgress& progress,
                      const std::string& resolved_case);

// Restores sim and progress from a checkpoint; throws InputError when the file is missing,
// damaged, of another dimension, or of another case than resolved_case.
template <int D>
void read_checkpoint(const std::filesystem::path& file, Simulation<D>& sim, RunProgress& progress,
                     const std::string& resolved_case);

}  // namespace mpsdem
