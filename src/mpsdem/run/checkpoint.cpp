#include "mpsdem/run/checkpoint.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "mpsdem/core/error.hpp"
#include "mpsdem/io/atomic_file.hpp"
#include "mpsdem/io/binary_stream.hpp"

namespace mpsdem {

namespace {
constexpr char kMagic[8] = {'M', 'P', 'S', 'D', 'E', 'M', 'C', 'K'};
constexpr std::uint32_t kFormat = 5;  // 2: particle ids (the fluid is sorted by cell), unclamped pressures; 3: wall guard count; 4: the same by solid; 5: and by particle
}  // namespace

template <int D>
void write_checkpoint(const std::filesystem::path& file, const Simulation<D>& sim, const RunProgress& pr,
                      const std::string& resolved_case) {
  BinaryWriter w;
  for (char c : kMagic) w.put(c);
  w.put(kFormat);
  w.put<std::uint32_t>(D);
  w.put_string(resolved_case);
  w.put(pr.next_frame);
  w.put(pr.next_probe);
  w.put(pr.frames);
  w.put(pr.ppe_iterations);
  w.put(pr.ppe_max_iterations);
  w.put(pr.dt_min_seen);
  w.put(pr.dt_max_seen);
  w.put(pr.wall_seconds);
  w.put(pr.sessions);
  w.put<std::uint64_t>(pr.pvd.size());
  for (const auto& [t, f] : pr.pvd) {
    w.put(t);
    w.put_string(f);
  }
  sim.write_state(w);
  write_file_atomic(file, w.bytes());
}

template <int D>
void read_checkpoint(const std::filesystem::path& file, Simulation<D>& sim, RunProgress& pr,
                     const std::string& resolved_case) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "no checkpoint to resume from (the run wrote none yet)");
  std::ostringstream ss;
  ss << in.rdbuf();
  BinaryReader r(ss.str(), file.string());
  for (char c : kMagic) {
    if (r.get<char>() != c) r.fail("not an mpsdem checkpoint");
  }
  const auto format = r.get<std::uint32_t>();
  if (format != kFormat) r.fail(fmt::format("format {} (this program reads format {})", format, kFormat));
  const auto dim = r.get<std::uint32_t>();
  if (dim != static_cast<std::uint32_t>(D)) r.fail(fmt::format("a {}D state for a {}D case", dim, D));
  if (r.get_string() != resolved_case) {
    r.fail("it was written for another case (the run folder's case.toml differs from the checkpoint's)");
  }
  pr.next_frame = r.get<std::uint64_t>();
  pr.next_probe = r.get<double>();
  pr.frames = r.get<std::uint64_t>();
  pr.ppe_iterations = r.get<std::int64_t>();
  pr.ppe_max_iterations = r.get<std::int32_t>();
  pr.dt_min_seen = r.get<double>();
  pr.dt_max_seen = r.get<double>();
  pr.wall_seconds = r.get<double>();
  pr.sessions = r.get<std::uint64_t>();
  const auto frames = r.get<std::uint64_t>();
  if (frames > 100000000) r.fail("an impossible frame count");
  pr.pvd.clear();
  for (std::uint64_t k = 0; k < frames; ++k) {
    const double t = r.get<double>();
    pr.pvd.emplace_back(t, r.get_string());
  }
  sim.read_state(r);
  if (!r.at_end()) r.fail("trailing bytes");
}

template void write_checkpoint<2>(const std::filesystem::path&, const Simulation<2>&, const RunProgress&, const std::string&);
template void write_checkpoint<3>(const std::filesystem::path&, const Simulation<3>&, const RunProgress&, const std::string&);
template void read_checkpoint<2>(const std::filesystem::path&, Simulation<2>&, RunProgress&, const std::string&);
template void read_checkpoint<3>(const std::filesystem::path&, Simulation<3>&, RunProgress&, const std::string&);

}  // namespace mpsdem
