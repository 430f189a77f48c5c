#include "mpsdem/setup/toml_reader.hpp"

#include <cmath>

#include "mpsdem/core/error.hpp"

namespace mpsdem {

namespace {
std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}
}  // namespace

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

TomlReader::TomlReader(const toml::table& table, std::string path)
    : table_(table), path_(std::move(path)) {}

std::string TomlReader::key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }

bool TomlReader::has(const std::string& k) const { return table_.contains(k); }

void TomlReader::fail(const std::string& k, const std::string& problem) const {
  throw InputError(key(k), problem);
}

const toml::node* TomlReader::node(const std::string& k) {
  used_.insert(k);
  return table_.get(k);
}

double TomlReader::as_number(const toml::node& n, const std::string& full) const {
  double v;
  if (auto f = n.as_floating_point()) {
    v = f->get();
  } else if (auto i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    throw InputError(full, "expected a number, got " + type_name(n));
  }
  if (!std::isfinite(v)) throw InputError(full, "must be a finite number");
  return v;
}

double TomlReader::number(const std::string& k) {
  const toml::node* n = node(k);
  if (!n) fail(k, "required number is missing");
  return as_number(*n, key(k));
}

double TomlReader::number(const std::string& k, double fallback) {
  const toml::node* n = node(k);
  return n ? as_number(*n, key(k)) : fallback;
}

double TomlReader::positive(const std::string& k) {
  const double v = number(k);
  if (!(v > 0.0)) fail(k, fmt::format("must be > 0 (got {})", v));
  return v;
}

double TomlReader::positive(const std::string& k, double fallback) {
  const double v = number(k, fallback);
  if (!(v > 0.0)) fail(k, fmt::format("must be > 0 (got {})", v));
  return v;
}

long long TomlReader::integer(const std::string& k, long long fallback) {
  const toml::node* n = node(k);
  if (!n) return fallback;
  if (auto i = n->as_integer()) return i->get();
  fail(k, "expected an integer, got " + type_name(*n));
}

bool TomlReader::boolean(const std::string& k, bool fallback) {
  const toml::node* n = node(k);
  if (!n) return fallback;
  if (auto b = n->as_boolean()) return b->get();
  fail(k, "expected true or false, got " + type_name(*n));
}

std::string TomlReader::string(const std::string& k) {
  const toml::node* n = node(k);
  if (!n) fail(k, "required string is missing");
  if (auto s = n->as_string()) return s->get();
  fail(k, "expected a string, got " + type_name(*n));
}

std::string TomlReader::string(const std::string& k, const std::string& fallback) {
  return has(k) ? string(k) : (used_.insert(k), fallback);
}

std::string TomlReader::choice(const std::string& k, const std::vector<std::string>& choices,
                               const std::string& fallback) {
  const std::string v = string(k, fallback);
  for (const auto& c : choices) {
    if (c == v) return v;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "'" : ", '") + c + "'";
  fail(k, fmt::format("'{}' is not one of {}", v, list));
}

std::vector<double> TomlReader::numbers(const std::string& k) {
  const toml::node* n = node(k);
  if (!n) fail(k, "required array of numbers is missing");
  const toml::array* a = n->as_array();
  if (!a) fail(k, "expected an array of numbers, got " + type_name(*n));
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    out.push_back(as_number((*a)[i], fmt::format("{}[{}]", key(k), i)));
  }
  return out;
}

std::vector<std::string> TomlReader::strings(const std::string& k) {
  const toml::node* n = node(k);
  if (!n) fail(k, "required array of strings is missing");
  const toml::array* a = n->as_array();
  if (!a) fail(k, "expected an array of strings, got " + type_name(*n));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const auto* s = (*a)[i].as_string();
    if (!s) throw InputError(fmt::format("{}[{}]", key(k), i), "expected a string");
    out.push_back(s->get());
  }
  return out;
}

template <int D>
Vec<D> TomlReader::vec(const std::string& k) {
  const std::vector<double> v = numbers(k);
  if (v.size() != static_cast<std::size_t>(D)) {
    fail(k, fmt::format("expected {} components for a {}D case, got {}", D, D, v.size()));
  }
  Vec<D> out;
  for (int d = 0; d < D; ++d) out[d] = v[d];
  return out;
}

template <int D>
Vec<D> TomlReader::vec(const std::string& k, const Vec<D>& fallback) {
  if (!has(k)) {
    used_.insert(k);
    return fallback;
  }
  return vec<D>(k);
}

template <int D>
std::vector<Vec<D>> TomlReader::points(const std::string& k, std::size_t min_count) {
  const toml::node* n = node(k);
  if (!n) fail(k, "required array of points is missing");
  const toml::array* a = n->as_array();
  if (!a) fail(k, "expected an array of points like [[x, y], ...], got " + type_name(*n));
  if (a->size() < min_count) {
    fail(k, fmt::format("needs at least {} points, got {}", min_count, a->size()));
  }
  std::vector<Vec<D>> out;
  for (std::size_t i = 0; i < a->size(); ++i) {
    const std::string full = fmt::format("{}[{}]", key(k), i);
    const toml::array* p = (*a)[i].as_array();
    if (!p || p->size() != static_cast<std::size_t>(D)) {
      throw InputError(full, fmt::format("expected a point of {} numbers", D));
    }
    Vec<D> q;
    for (int d = 0; d < D; ++d) q[d] = as_number((*p)[static_cast<std::size_t>(d)], full);
    out.push_back(q);
  }
  return out;
}

TomlReader TomlReader::table(const std::string& k) {
  const toml::node* n = node(k);
  if (!n) fail(k, "required table is missing");
  const toml::table* t = n->as_table();
  if (!t) fail(k, "expected a table, got " + type_name(*n));
  return TomlReader(*t, key(k));
}

std::optional<TomlReader> TomlReader::optional_table(const std::string& k) {
  if (!has(k)) return std::nullopt;
  return table(k);
}

std::vector<TomlReader> TomlReader::tables(const std::string& k) {
  const toml::node* n = node(k);
  std::vector<TomlReader> out;
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a) fail(k, fmt::format("expected an array of tables ([[{}]]), got {}", k, type_name(*n)));
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::table* t = (*a)[i].as_table();
    const std::string full = fmt::format("{}[{}]", key(k), i);
    if (!t) throw InputError(full, "expected a table");
    out.emplace_back(*t, full);
  }
  return out;
}

void TomlReader::finish() const {
  for (const auto& [k, v] : table_) {
    const std::string name(k.str());
    if (used_.count(name)) continue;
    std::string best;
    std::size_t best_d = 3;
    for (const auto& u : used_) {
      const std::size_t d = edit_distance(name, u);
      if (d < best_d) {
        best_d = d;
        best = u;
      }
    }
    std::string msg = "unknown key";
    if (!best.empty()) msg += " (did you mean '" + key(best) + "'?)";
    throw InputError(key(name), msg);
  }
}

template Vec<2> TomlReader::vec<2>(const std::string&);
template Vec<3> TomlReader::vec<3>(const std::string&);
template Vec<2> TomlReader::vec<2>(const std::string&, const Vec<2>&);
template Vec<3> TomlReader::vec<3>(const std::string&, const Vec<3>&);
template std::vector<Vec<2>> TomlReader::points<2>(const std::string&, std::size_t);
template std::vector<Vec<3>> TomlReader::points<3>(const std::string&, std::size_t);

}  // namespace mpsdem
