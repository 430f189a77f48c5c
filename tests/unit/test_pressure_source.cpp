// The weight gamma of eq. 8: per step (the paper), or held at the stiffness of dt = l0 / gamma_speed.
#include <gtest/gtest.h>

#include "mpsdem/mps/parameters.hpp"
#include "mpsdem/mps/pressure_equation.hpp"

namespace mpsdem {
namespace {

TEST(PressureSource, GammaPerStepByDefault) {
  MpsParameters<2> p;
  p.spacing = 0.01;
  p.gamma = 0.01;
  EXPECT_DOUBLE_EQ(p.gamma_at(1e-4), 0.01);
  EXPECT_DOUBLE_EQ(p.gamma_at(5e-4), 0.01);
}

TEST(PressureSource, GammaSpeedKeepsTheDensityTermStiffnessFixed) {
  MpsParameters<2> p;
  p.spacing = 0.02;
  p.gamma = 0.01;
  p.gamma_speed = 100.0;
  EXPECT_DOUBLE_EQ(p.gamma_at(2e-4), 0.01);  // dt = l0 / c: gamma itself
  EXPECT_NEAR(p.gamma_at(5e-4), 0.0625, 1e-15);
  EXPECT_DOUBLE_EQ(p.gamma_at(1.0), 1.0);    // capped
  // The density term's pressure per unit deviation, gamma rho / dt^2, is the same at every step.
  const double n0 = 10.0, n = 10.1;
  for (double dt : {1e-4, 2.5e-4, 5e-4}) {
    const PressureSource s{1000.0, dt, p.gamma_at(dt), n0};
    const PressureSource ref{1000.0, 2e-4, 0.01, n0};
    EXPECT_NEAR(mixed_source(s, 0.0, n), mixed_source(ref, 0.0, n), 1e-9 * std::abs(mixed_source(ref, 0.0, n)));
  }
}

}  // namespace
}  // namespace mpsdem
