// The weight gamma of eq. 8: per step (the paper), or held at the stiffness of dt = l0 / gamma_speed;
// and the density term's weight where the number density is below n0 (expansion_weight).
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

TEST(PressureSource, ExpansionWeightScalesOnlyTheDeficit) {
  const double n0 = 10.0;
  const PressureSource paper{1000.0, 1e-4, 0.01, n0};
  PressureSource weighted = paper;
  weighted.expansion_weight = 0.25;
  EXPECT_DOUBLE_EQ(paper.expansion_weight, 1.0);  // the paper's symmetric term by default
  // Compressed (n > n0): the full term, the divergence part untouched.
  EXPECT_DOUBLE_EQ(mixed_source(weighted, 0.3, 10.2), mixed_source(paper, 0.3, 10.2));
  // Expanded (n < n0): the density part a quarter as strong, the divergence part the same.
  const double div_part = mixed_source(paper, 0.3, n0);
  const double paper_density = mixed_source(paper, 0.3, 9.8) - div_part;
  const double weighted_density = mixed_source(weighted, 0.3, 9.8) - div_part;
  EXPECT_GT(paper_density, 0.0);  // a deficit pulls (a positive source lowers the pressure)
  EXPECT_NEAR(weighted_density, 0.25 * paper_density, 1e-12 * paper_density);
  // At n0 the term is continuous.
  EXPECT_DOUBLE_EQ(mixed_source(weighted, 0.3, n0), div_part);
}

}  // namespace
}  // namespace mpsdem
