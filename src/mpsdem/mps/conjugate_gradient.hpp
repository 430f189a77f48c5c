#pragma once
// Preconditioned conjugate gradient on an operator given as a product (A may be matrix-free).
// Eigen's ConjugateGradient needs A as a matrix expression; ours takes two callables.
#include <Eigen/Core>

#include "mpsdem/mps/pressure_solver.hpp"

namespace mpsdem {

// apply(x, y): y = A x; precondition(r, z): z = M^-1 r (both SPD, M fixed during the solve).
// Stops at |b - A x| <= tolerance |b| (b = 0: x = 0); x holds the initial guess on entry.
template <class Apply, class Precondition>
SolveStats preconditioned_cg(Apply&& apply, Precondition&& precondition, const Eigen::VectorXd& b,
                             Eigen::VectorXd& x, double tolerance, int max_iterations) {
  SolveStats s;
  const double bnorm = b.norm();
  if (bnorm == 0.0) {
    x.setZero();
    s.converged = true;
    return s;
  }
  const Eigen::Index n = b.size();
  Eigen::VectorXd r(n), z(n), d(n), q(n);
  apply(x, q);
  r = b - q;
  double rel = r.norm() / bnorm;
  int its = 0;
  if (rel > tolerance) {
    precondition(r, z);
    d = z;
    double rz = r.dot(z);
    while (its < max_iterations) {
      apply(d, q);
      const double alpha = rz / d.dot(q);
      x += alpha * d;
      r -= alpha * q;
      ++its;
      rel = r.norm() / bnorm;
      if (rel <= tolerance) break;
      precondition(r, z);
      const double rz_next = r.dot(z);
      d = z + (rz_next / rz) * d;
      rz = rz_next;
    }
  }
  s.iterations = its;
  s.residual = rel;
  s.converged = rel <= tolerance;
  return s;
}

}  // namespace mpsdem
