// The step's timings: the pressure solver's preconditioner setup is its own phase, counted on the
// steps that rebuild it and nowhere else.
#include <gtest/gtest.h>

#include "mpsdem/core/phase_timer.hpp"
#include "support/run_case.hpp"

namespace mpsdem {
namespace {

template <int D>
double seconds(const Simulation<D>& sim, Phase p) {
  return sim.timer().seconds(p);
}

#ifdef MPSDEM_HAVE_HYPRE
TEST(PpeSetupPhase, CountedOnTheStepsThatRebuildTheHierarchy) {
  auto sim = testing::load_simulation<2>("hydrostatic_2d", {"numerics.amg_reuse=3"});
  std::vector<double> setup;
  for (int step = 0; step < 4; ++step) {
    sim.advance(sim.next_dt());
    setup.push_back(seconds(sim, Phase::PpeSetup));
  }
  EXPECT_GT(setup[0], 0.0);         // step 0 builds the first hierarchy
  EXPECT_EQ(setup[1], setup[0]);    // steps 1 and 2 reuse it
  EXPECT_EQ(setup[2], setup[0]);
  EXPECT_GT(setup[3], setup[2]);    // step 3 rebuilds it
  EXPECT_GT(seconds(sim, Phase::PpeSolve), 0.0);
}
#endif

TEST(PpeSetupPhase, ZeroForASolverWithoutSetup) {
  auto sim = testing::load_simulation<2>("hydrostatic_2d", {"numerics.pressure_solver=cg-jacobi"});
  for (int step = 0; step < 2; ++step) sim.advance(sim.next_dt());
  EXPECT_EQ(seconds(sim, Phase::PpeSetup), 0.0);
  EXPECT_GT(seconds(sim, Phase::PpeSolve), 0.0);
}

}  // namespace
}  // namespace mpsdem
