#pragma once
// VTK XML PolyData (.vtp, raw appended binary) per frame and the .pvd series that ParaView opens.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "mpsdem/particles/particle_set.hpp"

namespace mpsdem {

// Writes one frame: position, velocity, pressure, number density ratio n/n0, kind, free-surface
// flag, body id, DEM flag, normal.
template <int D>
void write_vtp(const std::filesystem::path& path, const ParticleSet<D>& ps, double n0, double time);

class PvdSeries {
 public:
  explicit PvdSeries(std::filesystem::path path) : path_(std::move(path)) {}
  void add(double time, const std::string& relative_file);
  void write() const;  // atomic rewrite of the whole .pvd
  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }
  void assign(std::vector<std::pair<double, std::string>> entries) { entries_ = std::move(entries); }  // resume

 private:
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace mpsdem
