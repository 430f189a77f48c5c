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
// margin: rows and columns left out at each edge (the pairs' K_ij reaches one support further).
double interior_gradient_error(GradientCorrection correction, double jitter = 0.0, bool tension = false,
                               std::size_t margin = 3) {
  Arrangement a = make_arrangement(correction, jitter, false);
  if (tension) {
    a.params.clamp_negative_pressure = false;
    a.params.tensile_control = true;
    for (std::size_t i = 0; i < a.ps.size(); ++i) a.ps.p[i] -= 10000.0;
  }
  PressureSystem<2> sys;
  system_divergence(a.ps, a.near, a.params, a.ps.v, sys, a.div);
  assemble_pressure_system(a.ps, a.near, a.all, a.params, 1e-3, a.div, sys, false);
  std::vector<Vec<2>> grad(a.ps.size(), Vec<2>::Zero());
  pressure_gradient(a.ps, a.near, a.params, sys, grad);
  const Vec<2> b(300.0, -9810.0);
  double worst = 0.0;
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) {
    const std::size_t f = i - a.ps.fluid_begin;
    const std::size_t col = f % 24, row = f / 24;
    if (col < margin || col + margin > 23 || row < margin || row + margin > 23) continue;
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

// The operator of `correction` on the jittered block over the floor (its top row free surface),
// assembled and matrix-free: A symmetric positive definite, the two products equal, the
// correction's matrices set. Returns A.
Eigen::MatrixXd checked_operator(Arrangement& a, unsigned seed) {
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) a.ps.surface[i] = a.ps.x[i].y() > 0.225;
  PressureSystem<2> assembled, free;
  for (PressureSystem<2>* sys : {&assembled, &free}) {
    system_divergence(a.ps, a.near, a.params, a.ps.v, *sys, a.div);
    assemble_pressure_system(a.ps, a.near, a.all, a.params, 1e-3, a.div, *sys, sys == &assembled);
    assemble_compact_operator(a.ps, a.near, a.params, *sys);
  }
  const bool pairs = a.params.gradient_correction == GradientCorrection::MomentMatrixPairs;
  EXPECT_EQ(assembled.correction.empty(), pairs);
  EXPECT_EQ(assembled.pair_correction.empty(), !pairs);
  const Eigen::MatrixXd m = Eigen::MatrixXd(assembled.a);
  EXPECT_LT((m - m.transpose()).norm(), 1e-12 * m.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues().minCoeff(), 0.0);
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Vec<2>> scratch;
  Eigen::VectorXd x(assembled.b.size()), y;
  for (Eigen::Index k = 0; k < x.size(); ++k) x[k] = normal(rng);
  const Eigen::VectorXd ya = assembled.a * x;
  apply_pressure_operator(free, x, y, scratch);
  EXPECT_LT((ya - y).norm(), 1e-12 * ya.norm());
  return m;
}

TEST(GradientCorrection, OperatorStaysSymmetricPositiveDefiniteAndMatrixFreeEqualsAssembled) {
  Arrangement a = make_arrangement(GradientCorrection::MomentMatrix, 0.15, true);
  const Eigen::MatrixXd m = checked_operator(a, 5);
  // And the correction changed the operator (the jittered arrangement has M != I).
  MpsParameters<2> plain_params = a.params;
  plain_params.gradient_correction = GradientCorrection::None;
  PressureSystem<2> plain;
  assemble_pressure_system(a.ps, a.near, a.all, plain_params, 1e-3, a.div, plain, true);
  EXPECT_GT((Eigen::MatrixXd(plain.a) - m).norm(), 1e-3 * m.norm());
}

// numerics.near_surface_gradient = "plain": C = I exactly on the free surface and on every fluid
// particle with a free-surface one within re, the full correction everywhere else; the pair form's
// operator stays symmetric positive definite.
TEST(GradientCorrection, PlainNearTheSurfaceLeavesEq4ThereAndTheCorrectionElsewhere) {
  Arrangement a = make_arrangement(GradientCorrection::MomentMatrixPairs, 0.15, true);
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) a.ps.surface[i] = a.ps.x[i].y() > 0.22;  // rows 22 and 23 (jittered by 0.15 l0)
  std::vector<Mat<2>> full, plain;
  moment_matrix_correction(a.ps, a.near, a.params.w_density, a.params.n0(), full);
  moment_matrix_correction(a.ps, a.near, a.params.w_density, a.params.n0(), plain, false, true);
  std::size_t on_surface = 0, beside = 0, corrected = 0;
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) {
    const std::size_t f = i - a.ps.fluid_begin;
    if (near_free_surface(a.ps, a.near, a.params.w_density, i)) {
      EXPECT_EQ(plain[f], (Mat<2>::Identity()));
      ++(a.ps.surface[i] ? on_surface : beside);
    } else {
      EXPECT_EQ(plain[f], full[f]);
      corrected += (full[f] - Mat<2>::Identity()).norm() > 1e-3;
    }
  }
  EXPECT_EQ(on_surface, 2u * 24u);  // the two top rows
  EXPECT_GT(beside, 24u);  // the row under them (l0 from row 22) and some of the next (2 l0, jittered about re = 2.1 l0)
  EXPECT_GT(corrected, 300u);       // the jittered interior keeps its C != I
  a.params.plain_gradient_near_surface = true;
  checked_operator(a, 17);
}

// The pair form ("moment_matrix_pairs"): where C is uniform (the affinely strained block, two
// supports from its edge) K_ij = C and -D_K^T p is exact for a linear p, as the per-particle form.
TEST(GradientCorrection, PairFormExactForALinearFieldWhereTheStrainIsUniform) {
  const double plain = interior_gradient_error(GradientCorrection::None, 0.0, false, 5);
  const double pairs = interior_gradient_error(GradientCorrection::MomentMatrixPairs, 0.0, false, 5);
  std::printf("linear field on the strained block, two supports in: eq. 4 off by %.4f, pair form by %.2e\n", plain,
              pairs);
  EXPECT_GT(plain, 0.02);
  EXPECT_LT(pairs, 1e-9);
  // In tension the switch takes K_ij with it: exact there too.
  EXPECT_LT(interior_gradient_error(GradientCorrection::MomentMatrixPairs, 0.0, true, 5), 1e-9);
}

// What the pair form is for: D_K keeps D's antisymmetry, so the pressure's power on a velocity
// field is -p^T D_K u exactly (zero when the projection has made D_K u = 0), the pressure forces
// sum to what the walls take (pairwise opposite inside the fluid), a uniform velocity has no
// divergence, and a linear one its trace wherever the strain is uniform.
TEST(GradientCorrection, PairFormIsTheAdjointOfItsDivergenceAndConservesMomentum) {
  Arrangement a = make_arrangement(GradientCorrection::MomentMatrixPairs, 0.15, false);
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) a.ps.surface[i] = 0;
  PressureSystem<2> sys;
  std::vector<double> div;
  system_divergence(a.ps, a.near, a.params, a.ps.v, sys, div);
  ASSERT_EQ(sys.pair_correction.size(), a.ps.size() - a.ps.fluid_begin);
  EXPECT_TRUE(sys.correction.empty());
  assemble_pressure_system(a.ps, a.near, a.all, a.params, 1e-3, div, sys, true);
  std::vector<Vec<2>> grad(a.ps.size(), Vec<2>::Zero());
  pressure_gradient(a.ps, a.near, a.params, sys, grad);
  // Power: sum_i u_i . grad p_i = -sum_rows p_r (D_K u)_r (every particle a row: no surface).
  double power = 0.0, work = 0.0, scale = 0.0;
  Vec<2> total = Vec<2>::Zero();
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) {
    power += a.ps.v[i].dot(grad[i]);
    work -= a.ps.p[i] * div[i];
    scale += std::abs(a.ps.v[i].dot(grad[i]));
    total += grad[i];
  }
  EXPECT_LT(std::abs(power - work), 1e-10 * scale);
  // No walls here: the pressure forces of the (p_i + p_j) pairs cancel over the block.
  double largest = 0.0;
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) largest = std::max(largest, grad[i].norm());
  EXPECT_LT(total.norm(), 1e-9 * largest);
  // A uniform velocity: no divergence anywhere (Galilean invariance, C varying or not).
  std::vector<Vec<2>> uniform(a.ps.size(), Vec<2>(0.3, -0.2));
  PressureSystem<2> sys2;
  system_divergence(a.ps, a.near, a.params, uniform, sys2, div);
  double worst = 0.0;
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) worst = std::max(worst, std::abs(div[i]));
  EXPECT_LT(worst, 1e-9);
}

TEST(GradientCorrection, PairFormDivergenceOfALinearVelocityWhereTheStrainIsUniform) {
  Arrangement a = make_arrangement(GradientCorrection::MomentMatrixPairs, 0.0, false);
  Mat<2> grad_u;
  grad_u << 0.4, -0.7, 1.1, 0.25;  // trace 0.65 1/s
  std::vector<Vec<2>> u(a.ps.size());
  for (std::size_t i = 0; i < a.ps.size(); ++i) u[i] = grad_u * a.ps.x[i];
  PressureSystem<2> sys, plain_sys;
  std::vector<double> div, plain_div;
  system_divergence(a.ps, a.near, a.params, u, sys, div);
  MpsParameters<2> plain = a.params;
  plain.gradient_correction = GradientCorrection::None;
  system_divergence(a.ps, a.near, plain, u, plain_sys, plain_div);
  double worst = 0.0, worst_plain = 0.0;
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) {
    const std::size_t f = i - a.ps.fluid_begin, col = f % 24, row = f / 24;
    if (col < 5 || col > 18 || row < 5 || row > 18) continue;
    worst = std::max(worst, std::abs(div[i] - grad_u.trace()));
    worst_plain = std::max(worst_plain, std::abs(plain_div[i] - grad_u.trace()));
  }
  std::printf("linear velocity on the strained block: eq. 5 off by %.4f 1/s, pair form by %.2e 1/s (trace 0.65)\n",
              worst_plain, worst);
  EXPECT_GT(worst_plain, 0.01);
  EXPECT_LT(worst, 1e-9);
}

TEST(GradientCorrection, PairFormOperatorSymmetricPositiveDefiniteAndMatrixFreeEqualsAssembled) {
  Arrangement a = make_arrangement(GradientCorrection::MomentMatrixPairs, 0.15, true);
  checked_operator(a, 7);
}

// numerics.wall_pairs = "normal": the block over the floor, shifted along it by 0.3 h (off the
// wall particles' columns, where a fluid particle is not centred among them), every fluid particle
// sliding along the floor at 0.1 m/s. The fluid-solid pairs along the floor's normal see no motion
// across it; with the offsets as they are the corrugated floor reads the sliding as divergence.
Arrangement sliding_block(bool normal_wall_pairs) {
  Arrangement a;
  const double h = 0.01;
  a.params.spacing = h;
  a.params.gravity = Vec<2>(0.0, -9.81);
  a.params.gradient_correction = GradientCorrection::MomentMatrixPairs;
  a.params.normal_wall_pairs = normal_wall_pairs;
  a.params.finalize();
  testing::add_floor(a.ps, h, -3, 27, true);
  a.ps.fluid_begin = a.ps.size();
  for (int j = 0; j < 24; ++j) {
    for (int i = 0; i < 24; ++i) a.ps.add(Vec<2>((i + 0.8) * h, (j + 0.5) * h), Kind::Fluid);
  }
  for (std::size_t i = 0; i < a.ps.size(); ++i) {
    a.ps.v[i] = a.ps.is_fluid(i) ? Vec<2>(0.1, 0.0) : Vec<2>::Zero();
    a.ps.p[i] = 2000.0 - 9810.0 * a.ps.x[i].y();
  }
  a.prepare();
  return a;
}

// The largest |divergence| [1/s] over the fluid's columns away from the block's sides.
double sliding_divergence(Arrangement& a) {
  PressureSystem<2> sys;
  system_divergence(a.ps, a.near, a.params, a.ps.v, sys, a.div);
  double worst = 0.0;
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) {
    const std::size_t col = (i - a.ps.fluid_begin) % 24;
    if (col >= 3 && col <= 20) worst = std::max(worst, std::abs(a.div[i]));
  }
  return worst;
}

TEST(GradientCorrection, NormalWallPairsLetFluidSlideAlongAWall) {
  Arrangement offset = sliding_block(false), normal = sliding_block(true);
  const double with_offsets = sliding_divergence(offset), with_normals = sliding_divergence(normal);
  std::printf("fluid sliding at 0.1 m/s along the floor, off its lattice: divergence up to %.3e 1/s with the offsets, "
              "%.1e 1/s along the normals\n", with_offsets, with_normals);
  EXPECT_GT(with_offsets, 0.03);  // 0.067 1/s: 0.7 % of U / h
  EXPECT_LT(with_normals, 1e-12);
}

// The projected pairs keep the pair form's structure: A symmetric positive definite, matrix-free
// equal to assembled, and the pressure's power -p^T D_K u.
TEST(GradientCorrection, NormalWallPairsKeepTheOperatorAndTheAdjoint) {
  Arrangement a = sliding_block(true);
  checked_operator(a, 11);
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) a.ps.surface[i] = 0;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> speed(-0.1, 0.1);
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) a.ps.v[i] = Vec<2>(speed(rng), speed(rng));
  PressureSystem<2> sys;
  std::vector<double> div;
  system_divergence(a.ps, a.near, a.params, a.ps.v, sys, div);
  assemble_pressure_system(a.ps, a.near, a.all, a.params, 1e-3, div, sys, true);
  std::vector<Vec<2>> grad(a.ps.size(), Vec<2>::Zero());
  pressure_gradient(a.ps, a.near, a.params, sys, grad);
  // Walls at rest: the rows' divergence holds only fluid velocities, so the power over the fluid
  // equals -sum over every row (fluid and floor wall particles) of p_r (D_K u)_r.
  double power = 0.0, work = 0.0, scale = 0.0;
  for (std::size_t i = a.ps.fluid_begin; i < a.ps.size(); ++i) {
    power += a.ps.v[i].dot(grad[i]);
    scale += std::abs(a.ps.v[i].dot(grad[i]));
  }
  for (std::size_t i = 0; i < a.ps.size(); ++i) {
    if (a.ps.kind[i] != Kind::Dummy) work -= a.ps.p[i] * div[i];
  }
  EXPECT_LT(std::abs(power - work), 1e-10 * scale);
}

}  // namespace
}  // namespace mpsdem
