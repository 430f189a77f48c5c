#pragma once
// Reads cases/<name>/reference/: the reference CSV files (# comment lines, then a header) and
// tolerances.toml.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

namespace mpsdem::testing {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<double> column(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k) {
      if (header[k] == name) {
        std::vector<double> out;
        for (const auto& r : rows) out.push_back(r[k]);
        return out;
      }
    }
    throw std::runtime_error("no column " + name);
  }
};

inline Table read_reference(const std::string& case_name, const std::string& file) {
  const std::string path = std::string(MPSDEM_SOURCE_DIR) + "/cases/" + case_name + "/reference/" + file;
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  Table t;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (t.header.empty()) {
      t.header = cells;
      continue;
    }
    std::vector<double> r;
    for (const auto& c : cells) r.push_back(std::stod(c));
    t.rows.push_back(r);
  }
  return t;
}

// A tolerance of cases/<case>/reference/tolerances.toml: [key] field, field "target" (what the
// issue asks) or "guard" (the looser bound the default suite holds while a target is missed).
inline double tolerance(const std::string& case_name, const std::string& key, const std::string& field = "target") {
  const std::string path = std::string(MPSDEM_SOURCE_DIR) + "/cases/" + case_name + "/reference/tolerances.toml";
  const toml::table t = toml::parse_file(path);
  const auto v = t[key][field].value<double>();
  if (!v) throw std::runtime_error(path + ": no number " + key + "." + field);
  return *v;
}

// Linear interpolation of y(x) at xq (x ascending), clamped at the ends.
inline double interpolate(const std::vector<double>& x, const std::vector<double>& y, double xq) {
  if (xq <= x.front()) return y.front();
  if (xq >= x.back()) return y.back();
  std::size_t k = 1;
  while (x[k] < xq) ++k;
  const double s = (xq - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + s * (y[k] - y[k - 1]);
}

// The points of y(x) (x ascending) that are the highest within +-window of x, at least a window
// from either end: the maxima of an oscillation, without the step-to-step wiggles of a sampled run.
inline std::vector<std::pair<double, double>> local_maxima(const std::vector<double>& x, const std::vector<double>& y,
                                                           double window) {
  std::vector<std::pair<double, double>> peaks;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] - x.front() < window || x.back() - x[k] < window) continue;
    bool highest = true;  // x ascending: only the samples within the window are looked at
    for (std::size_t j = k; j-- > 0 && highest && x[k] - x[j] <= window;) highest = y[k] > y[j];
    for (std::size_t j = k + 1; j < x.size() && highest && x[j] - x[k] <= window; ++j) {
      highest = y[k] >= y[j];  // of equal values, the first
    }
    if (highest) peaks.emplace_back(x[k], y[k]);
  }
  return peaks;
}

}  // namespace mpsdem::testing
