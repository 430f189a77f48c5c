// The harmonic fit of the wavemaker test (tests/support/harmonic_heights.hpp) on synthetic signals
// with known harmonics, with and without noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "support/harmonic_heights.hpp"

namespace mpsdem {
namespace {

std::vector<double> samples(double from, double to, double dt) {
  std::vector<double> t;
  for (int k = 0; from + k * dt < to - 1e-12; ++k) t.push_back(from + k * dt);
  return t;
}

TEST(HarmonicHeights, RecoversEachHarmonic) {
  const auto t = samples(3.0, 5.0, 1e-3);
  std::vector<double> y;
  for (double s : t)
    y.push_back(0.3 + 0.025 * std::cos(2 * M_PI * s + 0.4) + 0.004 * std::sin(4 * M_PI * s) + 0.001 * std::cos(6 * M_PI * s));
  const auto f = testing::harmonic_heights(t, y, 1.0);
  EXPECT_NEAR(f.heights[0], 0.05, 1e-12);
  EXPECT_NEAR(f.heights[1], 0.008, 1e-12);
  EXPECT_NEAR(f.heights[2], 0.002, 1e-12);
  EXPECT_NEAR(f.mean, 0.3, 1e-12);
  EXPECT_LT(f.rms_residual, 1e-12);
}

TEST(HarmonicHeights, NoiseRaisesTheRangeNotTheFit) {
  // Noise a sixth of the amplitude: the samples' range 20 % or more above the height, the fit within 1 %.
  const auto t = samples(3.0, 5.0, 1e-3);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.004);
  std::vector<double> y;
  for (double s : t) y.push_back(0.025 * std::sin(2 * M_PI * s) + noise(rng));
  const auto f = testing::harmonic_heights(t, y, 1.0);
  EXPECT_NEAR(f.heights[0], 0.05, 5e-4);
  EXPECT_GT(*std::max_element(y.begin(), y.end()) - *std::min_element(y.begin(), y.end()), 1.2 * 0.05);
  EXPECT_NEAR(f.rms_residual, 0.004, 2e-4);
}

TEST(HarmonicHeights, RefusesTooFewSamples) {
  EXPECT_THROW(testing::harmonic_heights({0.0, 0.1, 0.2}, {1.0, 0.0, -1.0}, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace mpsdem
