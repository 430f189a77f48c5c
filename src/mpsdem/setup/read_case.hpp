#pragma once
// case.toml -> CaseSpec<D>, with every check of user input. Errors name the key and the problem.
#include <toml++/toml.h>

#include <string>
#include <vector>

#include "mpsdem/setup/case_spec.hpp"

namespace mpsdem {

// Parses a file; a missing file or a TOML syntax error is an InputError.
toml::table parse_case_file(const std::string& path);

// Applies "a.b.c=value" overrides (value parsed as TOML, else taken as a string); "a.b.c="
// removes the key.
void apply_overrides(toml::table& root, const std::vector<std::string>& overrides);

// case.dimension (2 or 3).
int case_dimension(const toml::table& root);

template <int D>
CaseSpec<D> read_case(const toml::table& root);

}  // namespace mpsdem
