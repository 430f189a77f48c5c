// The threaded V-cycle of "amg-cg" (mps/multigrid_cycle.hpp) against hypre's own cycle on the
// same BoomerAMG hierarchy, and the properties CG needs of it.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "mpsdem/mps/multigrid_cycle.hpp"
#include "mpsdem/mps/pressure_solver.hpp"
#ifdef MPSDEM_HAVE_HYPRE
#include "mpsdem/mps/hypre_solver.hpp"
#endif

namespace {

using mpsdem::CsrMatrix;

// The 5-point Laplacian on an m x m grid with Dirichlet boundaries (SPD), each row's diagonal
// first, as the compact operator stores it.
CsrMatrix poisson(int m) {
  std::vector<int> outer{0}, inner;
  std::vector<double> value;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      inner.push_back(i * m + j);
      value.push_back(4.0);
      const int di[4] = {-1, 1, 0, 0}, dj[4] = {0, 0, -1, 1};
      for (int k = 0; k < 4; ++k) {
        const int a = i + di[k], b = j + dj[k];
        if (a < 0 || a >= m || b < 0 || b >= m) continue;
        inner.push_back(a * m + b);
        value.push_back(-1.0);
      }
      outer.push_back(static_cast<int>(inner.size()));
    }
  }
  const int n = m * m;
  return CsrMatrix(Eigen::Map<const CsrMatrix>(n, n, static_cast<Eigen::Index>(inner.size()), outer.data(),
                                               inner.data(), value.data()));
}

Eigen::VectorXd random_vector(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::VectorXd v(n);
  for (Eigen::Index k = 0; k < n; ++k) v[k] = normal(rng);
  return v;
}

TEST(MultigridCycle, ParallelKernelsEqualEigensProducts) {
  const CsrMatrix a = poisson(40);
  const Eigen::VectorXd x = random_vector(a.rows(), 1), f = random_vector(a.rows(), 2);
  Eigen::VectorXd y, res;
  mpsdem::parallel_product(a, x, y);
  mpsdem::parallel_residual(a, f, x, res);
  const Eigen::VectorXd ax = a * x;
  EXPECT_LT((y - ax).norm(), 1e-13 * ax.norm());
  EXPECT_LT((res - (f - ax)).norm(), 1e-13 * ax.norm());
}

#ifdef MPSDEM_HAVE_HYPRE
TEST(MultigridCycle, RepeatsHypresVCycleOnItsHierarchy) {
  const CsrMatrix a = poisson(80);
  const double difference = mpsdem::boomeramg_cycle_difference(a, random_vector(a.rows(), 3));
  ASSERT_GE(difference, 0.0) << "the hierarchy was not copied (a single level, or other settings)";
  EXPECT_LT(difference, 1e-12);
}

TEST(MultigridCycle, ConvergesAsACgPreconditioner) {
  // The "amg-cg" solver on the Poisson matrix as both A and the compact operator: one V-cycle per
  // CG iteration must reduce the residual by 1e-10 in few iterations.
  const CsrMatrix a = poisson(80);
  auto solver = mpsdem::make_pressure_solver("amg-cg", 1e-10, 100);
  mpsdem::PressureOperatorView op;
  op.size = a.rows();
  op.compact = &a;
  op.apply = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) { y = a * x; };
  const Eigen::VectorXd b = random_vector(a.rows(), 4);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(a.rows());
  const mpsdem::SolveStats s = solver->solve(op, b, x);
  ASSERT_TRUE(s.converged);
  EXPECT_LE(s.iterations, 14);  // 11 with create_amg's settings (2026-12-15; 21 with aggressive coarsening)
  EXPECT_LT((b - a * x).norm(), 1.001e-10 * b.norm());
}
#endif

}  // namespace
