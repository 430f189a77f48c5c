#pragma once
// Typed, checked access to a TOML table. Every value a reader asks for is marked as used; finish()
// rejects any key left over (misspelt or unknown), suggesting the closest known key.
#include <toml++/toml.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "mpsdem/core/vec.hpp"

namespace mpsdem {

class TomlReader {
 public:
  TomlReader(const toml::table& table, std::string path);

  // The full dotted key for a child key ("numerics.spacing", "walls[1].points").
  std::string key(const std::string& k) const;
  bool has(const std::string& k) const;

  double number(const std::string& k);                  // required
  double number(const std::string& k, double fallback); // optional
  double positive(const std::string& k);                // required, > 0
  double positive(const std::string& k, double fallback);
  long long integer(const std::string& k, long long fallback);
  bool boolean(const std::string& k, bool fallback);
  std::string string(const std::string& k);
  std::string string(const std::string& k, const std::string& fallback);
  // A string that must be one of `choices`.
  std::string choice(const std::string& k, const std::vector<std::string>& choices,
                     const std::string& fallback);

  template <int D>
  Vec<D> vec(const std::string& k);
  template <int D>
  Vec<D> vec(const std::string& k, const Vec<D>& fallback);
  template <int D>
  std::vector<Vec<D>> points(const std::string& k, std::size_t min_count);
  std::vector<double> numbers(const std::string& k);
  std::vector<std::string> strings(const std::string& k);

  TomlReader table(const std::string& k);                 // required sub-table
  std::optional<TomlReader> optional_table(const std::string& k);
  std::vector<TomlReader> tables(const std::string& k);   // array of tables; empty when absent

  // Throws InputError for the first key of this table that nobody read.
  void finish() const;

  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& k, const std::string& problem) const;

 private:
  const toml::node* node(const std::string& k);
  double as_number(const toml::node& n, const std::string& full) const;

  const toml::table& table_;
  std::string path_;
  std::set<std::string> used_;
};

// Edit distance, for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace mpsdem
