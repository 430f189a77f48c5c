// Checkpoint state in-process: a fluid-only run continued from its saved state equals the
// uninterrupted run bit for bit; a non-finite value is a fault that names the particle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "mpsdem/core/error.hpp"
#include "mpsdem/io/binary_stream.hpp"
#include "support/run_case.hpp"

namespace mpsdem {
namespace {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(static_cast<const void*>(a.data()), static_cast<const void*>(b.data()),
                                             a.size() * sizeof(T)) == 0;
}

TEST(Restart, FluidOnlyResumeIsBitwise) {
  // Sorted by cell at steps 0, 25, 50 and 75: the resumed run sorts where the original did.
  const std::vector<std::string> coarse{"numerics.spacing=0.0146", "numerics.sort_interval=25"};
  auto a = testing::load_simulation<2>("dam_break_2d", coarse);
  for (int k = 0; k < 40; ++k) a.advance(a.next_dt());
  BinaryWriter w;
  a.write_state(w);
  for (int k = 0; k < 60; ++k) a.advance(a.next_dt());

  auto b = testing::load_simulation<2>("dam_break_2d", coarse);
  BinaryReader r(w.bytes(), "state");
  b.read_state(r);
  EXPECT_TRUE(r.at_end());
  for (int k = 0; k < 60; ++k) b.advance(b.next_dt());

  EXPECT_EQ(a.step_count(), b.step_count());
  EXPECT_EQ(a.time(), b.time());
  EXPECT_TRUE(same_bits(a.particles().x, b.particles().x));
  EXPECT_TRUE(same_bits(a.particles().v, b.particles().v));
  EXPECT_TRUE(same_bits(a.particles().p, b.particles().p));
  EXPECT_TRUE(same_bits(a.particles().id, b.particles().id));
}

TEST(Restart, StateOfAnotherCaseIsRefused) {
  auto a = testing::load_simulation<2>("dam_break_2d", {"numerics.spacing=0.0146"});
  BinaryWriter w;
  a.write_state(w);
  auto b = testing::load_simulation<2>("dam_break_2d", {"numerics.spacing=0.0073"});
  BinaryReader r(w.bytes(), "state");
  EXPECT_THROW(b.read_state(r), InputError);
  BinaryReader truncated(w.bytes().substr(0, 100), "state");
  EXPECT_THROW(a.read_state(truncated), InputError);
}

TEST(Faults, NonFiniteValueNamesTheParticle) {
  auto sim = testing::load_simulation<2>("hydrostatic_2d", {"numerics.spacing=0.02"});
  const std::size_t i = sim.particles().fluid_begin + 5;
  sim.particles().v[i].x() = std::numeric_limits<double>::quiet_NaN();
  try {
    sim.check_state();
    FAIL() << "no fault raised";
  } catch (const SimulationFault& f) {
    EXPECT_EQ(f.kind(), "not_finite");
    EXPECT_NE(std::string(f.what()).find("particle " + std::to_string(i)), std::string::npos) << f.what();
  }
}

}  // namespace
}  // namespace mpsdem
