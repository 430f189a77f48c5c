// The moment-matrix gradient correction (numerics.gradient_correction = "moment_matrix"): exact
// for a linear pressure on a strained arrangement where eq. 4 is not, and, applied inside the
// consistent operator, A = D C D^T + beta L stays symmetric positive definite with the
// matrix-free product equal to the assembled matrix.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <random>

#include "mpsdem/mps/gradient_correction.hpp"
#include "mpsdem/mps/pressure_equation.hpp"
#include "support/pressure_fixture.hpp"

namespace mpsdem {
namespace {

using Arrangement = testing::PressureFixture;

// A 24 x 24 block of fluid on the lattice mapped by F (a shear and a squeeze, as a wave strains
// the arrangement), p = p0 + b.x, no free surface flagged (every particle an unknown), optionally
// jittered; with a floor of wall and dummy particles when asked.
Arrangement make_arrangement(GradientCorrection correction, double jitter_fraction, bool floor) {
  Arrangement a;
  const double h = 0.01;
  a.params.spacing = h;
  a.params.gravity = Vec<2>(0.0, -9.81);
  a.params.gradient_correction = correction;
  a.params.finalize();
  Eigen::Matrix2d F;
  F << 1.0, 0.08, 0.0, 0.95;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-jitter_fraction * h, jitter_fraction * h), speed(-0.1, 0.1);
  auto& ps = a.ps;
  if (floor) testing::add_floor(ps, h, -3, 27);
  ps.fluid_begin = ps.size();
  for (int j = 0; j < 24; ++j) {
    for (int i = 0; i < 24; ++i) {
      const Vec<2> lattice((i + 0.5) * h, (j + 0.5) * h);
      const Vec<2> x = floor ? lattice : Vec<2>(F * lattice);
      ps.add(Vec<2>(x.x() + jitter(rng), x.y() + jitter(rng)), Kind::Fluid);
    }
  }
  const Vec<2> b(300.0, -9810.0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.p[i] = 2000.0 + b.dot(ps.x[i]);
    ps.v[i] = ps.is_fluid(i) ? Vec<2>(speed(rng), speed(rng)) : Vec<2>::Zero();
  }
  a.prepare();
  return a;
}

// The largest error of the gradient of p = p0 + b.x over the particles whose whole support lies
// inside the strained block (3 lattice rows and columns from its edge), relative to |b|.
// tension: every pressure negative, kept, with the tensile control (the (p_j - p_i) form).
double interior_gradient_error(GradientCorrection correction, double jitter = 0.0, bool tension = false) {
  Arrangement a = make_arrangement(correction, jitter, false);
  if (tension) {
    a.params.clamp_negative_pressure = false;
    a.params.tensile_control = true;
    for (std::size_t i = 0; i < a.ps.size(); ++i) a.ps.p[i] -= 10000.0;
  }
  PressureSystem<2> sys;
  assemble_pressure_system(a.ps, a.near, a.all, a.params, 1e-3, a.div, sys, false);
  std::vector<Vec<2>> grad(a.ps.size(), Vec<2>::Zero());
  pressure_gradient(a.ps, a.near, a.params, sys, grad);
  const Vec<2> b(300.0, -9810.0);
  double worst = 0.0;
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) {
    const std::size_t f = i - a.ps.fluid_begin;
    const std::size_t col = f % 24, row = f / 24;
    if (col < 3 || col > 20 || row < 3 || row > 20) continue;
    worst = std::max(worst, (grad[i] - b).norm() / b.norm());
  }
  return worst;
}

TEST(GradientCorrection, ExactForALinearFieldOnAStrainedArrangement) {
  const double plain = interior_gradient_error(GradientCorrection::None);
  const double corrected = interior_gradient_error(GradientCorrection::MomentMatrix);
  std::printf("linear field on the strained block, interior: eq. 4 off by %.4f, corrected by %.2e (of |grad p|)\n",
              plain, corrected);
  // Eq. 4 returns M b: off by the strain; C M b = b to round-off.
  EXPECT_GT(plain, 0.02);
  EXPECT_LT(corrected, 1e-9);
}

// In tension the (p_j - p_i) form sums b.r_ij exactly, so with C it is exact on any arrangement,
// jittered too; the switch has to take C with it (it subtracts C 2 p_i s, not 2 p_i s).
TEST(GradientCorrection, ExactInTensionOnADisorderedArrangement) {
  const double plain = interior_gradient_error(GradientCorrection::None, 0.15, true);
  const double corrected = interior_gradient_error(GradientCorrection::MomentMatrix, 0.15, true);
  std::printf("linear field in tension on the jittered block, interior: eq. 4 off by %.4f, corrected by %.2e\n", plain,
              corrected);
  EXPECT_GT(plain, 0.02);
  EXPECT_LT(corrected, 1e-9);
}

TEST(GradientCorrection, IdentityOnTheUndeformedLatticeAndBoundedAtItsEdge) {
  Arrangement a = make_arrangement(GradientCorrection::MomentMatrix, 0.0, true);
  std::vector<Mat<2>> c;
  moment_matrix_correction(a.ps, a.near, a.params.w_density, a.params.n0(), c);
  ASSERT_EQ(c.size(), 24u * 24u);
  // An interior particle of the unstrained block over the floor: C = I (n0 and M from the same
  // lattice); the top row (half its support): C grows normal to the edge, never past 1/floor.
  const Mat<2>& interior = c[12 * 24 + 12];
  EXPECT_LT((interior - Mat<2>::Identity()).norm(), 1e-12);
  const Mat<2>& top = c[23 * 24 + 12];
  EXPECT_GT(top(1, 1), 1.2);
  EXPECT_LE(Eigen::SelfAdjointEigenSolver<Mat<2>>(top).eigenvalues().maxCoeff(), 1.0 / kMomentMatrixFloor + 1e-12);
  // A particle beside the floor sees the wall and dummy particles: a full support, C = I.
  EXPECT_LT((c[0 * 24 + 12] - Mat<2>::Identity()).norm(), 1e-12);
}

TEST(GradientCorrection, OperatorStaysSymmetricPositiveDefiniteAndMatrixFreeEqualsAssembled) {
  Arrangement a = make_arrangement(GradientCorrection::MomentMatrix, 0.15, true);
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) a.ps.surface[i] = a.ps.x[i].y() > 0.225;  // the top row
  PressureSystem<2> assembled, free;
  assemble_pressure_system(a.ps, a.near, a.all, a.params, 1e-3, a.div, assembled, true);
  assemble_pressure_system(a.ps, a.near, a.all, a.params, 1e-3, a.div, free, false);
  assemble_compact_operator(a.ps, a.near, a.params, assembled);
  assemble_compact_operator(a.ps, a.near, a.params, free);
  ASSERT_FALSE(assembled.correction.empty());
  const Eigen::MatrixXd m = Eigen::MatrixXd(assembled.a);
  EXPECT_LT((m - m.transpose()).norm(), 1e-12 * m.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues().minCoeff(), 0.0);
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Vec<2>> scratch;
  Eigen::VectorXd x(assembled.b.size()), y;
  for (Eigen::Index k = 0; k < x.size(); ++k) x[k] = normal(rng);
  const Eigen::VectorXd ya = assembled.a * x;
  apply_pressure_operator(free, x, y, scratch);
  EXPECT_LT((ya - y).norm(), 1e-12 * ya.norm());
  // And the correction changed the operator (the jittered arrangement has M != I).
  MpsParameters<2> plain_params = a.params;
  plain_params.gradient_correction = GradientCorrection::None;
  PressureSystem<2> plain;
  assemble_pressure_system(a.ps, a.near, a.all, plain_params, 1e-3, a.div, plain, true);
  EXPECT_GT((Eigen::MatrixXd(plain.a) - m).norm(), 1e-3 * m.norm());
}

}  // namespace
}  // namespace mpsdem
