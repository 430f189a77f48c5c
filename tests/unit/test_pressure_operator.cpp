// The consistent PPE operator without its matrix (apply_pressure_operator) against the assembled
// matrix, on a disordered block of water over a floor with free-surface and film particles.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <random>

#include "mpsdem/mps/pressure_equation.hpp"
#include "mpsdem/mps/pressure_solver.hpp"
#include "support/pressure_fixture.hpp"

namespace mpsdem {
namespace {

using Block = testing::PressureFixture;

Block make_block() {
  Block b;
  const double h = 0.01;
  b.params.spacing = h;
  b.params.gravity = Vec<2>(0.0, -9.81);
  b.params.laplacian_weight = 0.7;
  b.params.finalize();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.15 * h, 0.15 * h), pressure(0.0, 800.0);
  auto& ps = b.ps;
  // Floor: one wall row and three dummy rows, 16 wide; then 12 x 8 fluid, disordered.
  testing::add_floor(ps, h, -2, 14);
  ps.fluid_begin = ps.size();
  for (int j = 0; j < 8; ++j) {
    for (int i = 0; i < 12; ++i) ps.add(Vec<2>((i + 0.5) * h + jitter(rng), (j + 0.5) * h + jitter(rng)), Kind::Fluid);
  }
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ps.p[i] = pressure(rng);
    ps.v[i] = ps.is_fluid(i) ? Vec<2>(jitter(rng) * 10.0, jitter(rng) * 10.0) : Vec<2>::Zero();
    ps.surface[i] = ps.is_fluid(i) && ps.x[i].y() > 7.0 * h;  // the top row
  }
  ps.film[3] = ps.film[4] = 1;  // two floor particles with a prescribed pressure
  b.prepare();
  return b;
}

// The block's system twice: with A assembled and matrix-free, each with its compact operator.
struct Systems {
  PressureSystem<2> assembled, free;
};

Systems assemble_both(const Block& blk) {
  Systems s;
  assemble_pressure_system(blk.ps, blk.near, blk.all, blk.params, 1e-3, blk.div, s.assembled, true);
  assemble_pressure_system(blk.ps, blk.near, blk.all, blk.params, 1e-3, blk.div, s.free, false);
  assemble_compact_operator(blk.ps, blk.near, blk.params, s.assembled);
  assemble_compact_operator(blk.ps, blk.near, blk.params, s.free);
  return s;
}

TEST(PressureOperator, MatrixFreeProductEqualsTheAssembledMatrix) {
  Block blk = make_block();
  Systems both = assemble_both(blk);
  PressureSystem<2>& assembled = both.assembled;
  PressureSystem<2>& free = both.free;
  ASSERT_TRUE(assembled.assembled);
  ASSERT_FALSE(free.assembled);
  ASSERT_EQ(assembled.b.size(), free.b.size());
  ASSERT_GT(assembled.unknowns, 50u);
  ASSERT_GT(assembled.particle_of.size(), assembled.unknowns);  // prescribed (film) rows exist
  // The right-hand sides (with the film pressures moved over) and the warm starts agree.
  EXPECT_LT((assembled.b - free.b).norm(), 1e-12 * assembled.b.norm());
  EXPECT_EQ(assembled.x, free.x);
  // And so does the product, on random vectors.
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Vec<2>> scratch;
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd x(assembled.b.size()), y;
    for (Eigen::Index k = 0; k < x.size(); ++k) x[k] = normal(rng);
    const Eigen::VectorXd ya = assembled.a * x;
    apply_pressure_operator(free, x, y, scratch);
    EXPECT_LT((ya - y).norm(), 1e-12 * ya.norm()) << "trial " << trial;
  }
}

// The default solver (matrix-free, AMG on the compact operator) and CG with a diagonal
// preconditioner on the assembled matrix reach the same pressures.
TEST(PressureOperator, SolversAgreeOnTheMatrixFreeAndTheAssembledSystem) {
  const auto names = pressure_solver_names();
  if (std::find(names.begin(), names.end(), "amg-cg") == names.end()) GTEST_SKIP() << "built without hypre";
  Block blk = make_block();
  Systems both = assemble_both(blk);
  PressureSystem<2>& assembled = both.assembled;
  PressureSystem<2>& free = both.free;
  auto amg = make_pressure_solver("amg-cg", 1e-10, 500);
  auto jacobi = make_pressure_solver("cg-jacobi", 1e-10, 5000);
  ASSERT_FALSE(amg->needs_matrix());
  std::vector<Vec<2>> scratch;
  PressureOperatorView op_free;
  op_free.size = free.b.size();
  op_free.compact = &free.compact;
  op_free.apply = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) { apply_pressure_operator(free, x, y, scratch); };
  op_free.sparsified = [&](CsrMatrix& m) { assemble_sparsified_operator(free, m); };  // as FluidSolver does
  PressureOperatorView op_assembled;
  op_assembled.size = assembled.b.size();
  op_assembled.matrix = &assembled.a;
  op_assembled.apply = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) { y.noalias() = assembled.a * x; };
  const SolveStats sa = amg->solve(op_free, free.b, free.x);
  const SolveStats sj = jacobi->solve(op_assembled, assembled.b, assembled.x);
  ASSERT_TRUE(sa.converged);
  ASSERT_TRUE(sj.converged);
  EXPECT_LT(sa.iterations, sj.iterations);
  EXPECT_LT((free.x - assembled.x).norm(), 1e-7 * assembled.x.norm());
}

TEST(PressureOperator, CompactOperatorIsSymmetricWithTheDecoupledRows) {
  Block blk = make_block();
  PressureSystem<2> sys;
  assemble_pressure_system(blk.ps, blk.near, blk.all, blk.params, 1e-3, blk.div, sys, true);
  assemble_compact_operator(blk.ps, blk.near, blk.params, sys);
  const Eigen::MatrixXd p = Eigen::MatrixXd(sys.compact);
  const Eigen::MatrixXd a = Eigen::MatrixXd(sys.a);
  EXPECT_LT((p - p.transpose()).norm(), 1e-12 * p.norm());
  // Same decoupled rows as A, with the same diagonal.
  for (Eigen::Index k = 0; k < a.rows(); ++k) {
    if (a.row(k).cwiseAbs().sum() == std::abs(a(k, k))) {
      EXPECT_DOUBLE_EQ(p(k, k), a(k, k)) << "slot " << k;
    }
  }
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p).eigenvalues().minCoeff(), 0.0);
}

// The matrix amg-cg sets its hierarchy up on: A's entries on the compact pattern, A's row sums,
// the same from the matrix-free D as from the assembled A; symmetric positive definite here.
TEST(PressureOperator, SparsifiedOperatorKeepsTheNearEntriesAndTheRowSumsOfA) {
  Block blk = make_block();
  const Systems both = assemble_both(blk);
  const PressureSystem<2>& assembled = both.assembled;
  const PressureSystem<2>& free = both.free;
  CsrMatrix from_d, from_a;
  assemble_sparsified_operator(free, from_d);
  assemble_sparsified_operator(assembled, from_a);
  const Eigen::MatrixXd m = Eigen::MatrixXd(from_d);
  const Eigen::MatrixXd a = Eigen::MatrixXd(assembled.a);
  const Eigen::MatrixXd p = Eigen::MatrixXd(free.compact);
  EXPECT_LT((m - Eigen::MatrixXd(from_a)).norm(), 1e-12 * m.norm());
  EXPECT_LT((m - m.transpose()).norm(), 1e-12 * m.norm());
  std::size_t dropped_somewhere = 0;
  for (Eigen::Index k = 0; k < m.rows(); ++k) {
    EXPECT_NEAR(m.row(k).sum(), a.row(k).sum(), 1e-12 * a.row(k).cwiseAbs().sum()) << "slot " << k;
    for (Eigen::Index j = 0; j < m.cols(); ++j) {
      if (j == k) continue;
      if (p(k, j) != 0.0) {
        EXPECT_NEAR(m(k, j), a(k, j), 1e-12 * std::abs(a(k, k))) << "slot " << k << ", " << j;
      } else {
        EXPECT_EQ(m(k, j), 0.0);
        dropped_somewhere += a(k, j) != 0.0;
      }
    }
  }
  EXPECT_GT(dropped_somewhere, 0u);  // A reaches further than the pattern: something was lumped
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues().minCoeff(), 0.0);
}

}  // namespace
}  // namespace mpsdem
