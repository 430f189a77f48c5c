#pragma once
// Preconditioned conjugate gradient on an operator given as a product (A may be matrix-free).
// Eigen's ConjugateGradient needs A as a matrix expression; ours takes two callables, and its
// vector operations are threaded (Eigen's are not).
#include <Eigen/Core>
#include <cmath>

#include "mpsdem/core/parallel.hpp"
#include "mpsdem/mps/pressure_solver.hpp"

namespace mpsdem {

// apply(x, y): y = A x; precondition(r, z): z = M^-1 r (both SPD, M fixed during the solve).
// Stops at |b - A x| <= tolerance |b| (b = 0: x = 0); x holds the initial guess on entry.
template <class Apply, class Precondition>
SolveStats preconditioned_cg(Apply&& apply, Precondition&& precondition, const Eigen::VectorXd& b,
                             Eigen::VectorXd& x, double tolerance, int max_iterations) {
  SolveStats s;
  const std::ptrdiff_t n = b.size();
  auto dot = [n](const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
    return ordered_sum(n, [&](std::ptrdiff_t i) { return u[i] * v[i]; });
  };
  const double bnorm = std::sqrt(dot(b, b));
  if (bnorm == 0.0) {
    x.setZero();
    s.converged = true;
    return s;
  }
  Eigen::VectorXd r(n), z(n), d(n), q(n);
  apply(x, q);
  parallel_for(n, [&](std::ptrdiff_t i) { r[i] = b[i] - q[i]; });
  double rel = std::sqrt(dot(r, r)) / bnorm;
  int its = 0;
  if (rel > tolerance) {
    precondition(r, z);
    parallel_for(n, [&](std::ptrdiff_t i) { d[i] = z[i]; });
    double rz = dot(r, z);
    while (its < max_iterations) {
      apply(d, q);
      const double alpha = rz / dot(d, q);
      // x += alpha d, r -= alpha q and |r|^2 in one pass.
      const double rr = ordered_sum(n, [&](std::ptrdiff_t i) {
        x[i] += alpha * d[i];
        r[i] -= alpha * q[i];
        return r[i] * r[i];
      });
      ++its;
      rel = std::sqrt(rr) / bnorm;
      if (rel <= tolerance) break;
      precondition(r, z);
      const double rz_next = dot(r, z);
      const double beta = rz_next / rz;
      parallel_for(n, [&](std::ptrdiff_t i) { d[i] = z[i] + beta * d[i]; });
      rz = rz_next;
    }
  }
  s.iterations = its;
  s.residual = rel;
  s.converged = rel <= tolerance;
  return s;
}

}  // namespace mpsdem
