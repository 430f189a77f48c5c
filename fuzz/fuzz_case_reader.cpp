// libFuzzer target for the case reader (scripts/fuzz): any bytes as a case file must give a case
// or an InputError, never a crash, a hang or an unbounded allocation. The scene is built only for
// cases the size guard accepts and that are small (the guard is what refuses huge ones).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <toml++/toml.h>

#include "mpsdem/core/error.hpp"
#include "mpsdem/setup/read_case.hpp"
#include "mpsdem/setup/scene.hpp"

namespace {

template <int D>
void read_and_build(const toml::table& root) {
  const auto spec = mpsdem::read_case<D>(root);
  mpsdem::check_case_size(spec);
  if (mpsdem::estimate_particle_count(spec) < 2.0e4) (void)mpsdem::build_scene(spec);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 1 << 16) return 0;
  try {
    const toml::table root = toml::parse(std::string_view(reinterpret_cast<const char*>(data), size));
    if (mpsdem::case_dimension(root) == 2) {
      read_and_build<2>(root);
    } else {
      read_and_build<3>(root);
    }
  } catch (const toml::parse_error&) {
  } catch (const mpsdem::InputError&) {
  }
  return 0;
}
