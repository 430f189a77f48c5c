#include "mpsdem/mps/gradient_correction.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace mpsdem {

template <int D>
void moment_matrix_correction(const ParticleSet<D>& ps, const NeighborList& near, const Kernel& w, double n0,
                              std::vector<Mat<D>>& correction, bool normal_wall_pairs, bool plain_near_surface) {
  const std::size_t fb = ps.fluid_begin;
  const std::size_t nf = ps.size() - fb;
  correction.resize(nf);
  const double c = D / n0;
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t i = fb + f;
    if (plain_near_surface && near_free_surface(ps, near, w, i)) {
      correction[f] = Mat<D>::Identity();
      continue;
    }
    Mat<D> m = Mat<D>::Zero();
    for (std::uint32_t j : near.of(i)) {
      const Vec<D> rij = ps.x[j] - ps.x[i];
      const double d2 = rij.squaredNorm();
      const double wij = w(std::sqrt(d2));
      if (wij <= 0.0) continue;
      const Vec<D> r = pair_offset(ps, i, j, rij, normal_wall_pairs);
      m.noalias() += (c * wij / d2) * r * r.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Mat<D>> eig(m);
    Vec<D> inverse = eig.eigenvalues();
    for (int k = 0; k < D; ++k) inverse[k] = 1.0 / std::max(inverse[k], kMomentMatrixFloor);
    correction[f] = eig.eigenvectors() * inverse.asDiagonal() * eig.eigenvectors().transpose();
  }
}

template <int D>
void pair_weighted_divergence(const ParticleSet<D>& ps, const NeighborList& near, const Kernel& w, double n0,
                              const std::vector<Mat<D>>& correction, const std::vector<Vec<D>>& u,
                              std::vector<double>& out, bool normal_wall_pairs) {
  const double c = D / n0;
  const std::size_t n = ps.size();
  out.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    if (ps.kind[i] == Kind::Dummy) {
      out[i] = 0.0;
      continue;
    }
    double s = 0.0;
    for (std::uint32_t j : near.of(i)) {
      const Vec<D> rij = ps.x[j] - ps.x[i];
      const double d2 = rij.squaredNorm();
      const double wij = w(std::sqrt(d2));
      if (wij <= 0.0) continue;
      const Vec<D> e = pair_weight(ps, correction, i, j) * Vec<D>((c * wij / d2) * pair_offset(ps, i, j, rij, normal_wall_pairs));
      s += e.dot(u[j] - u[i]);
    }
    out[i] = s;
  }
}

template void moment_matrix_correction<2>(const ParticleSet<2>&, const NeighborList&, const Kernel&, double,
                                          std::vector<Mat<2>>&, bool, bool);
template void moment_matrix_correction<3>(const ParticleSet<3>&, const NeighborList&, const Kernel&, double,
                                          std::vector<Mat<3>>&, bool, bool);

template void pair_weighted_divergence<2>(const ParticleSet<2>&, const NeighborList&, const Kernel&, double,
                                          const std::vector<Mat<2>>&, const std::vector<Vec<2>>&,
                                          std::vector<double>&, bool);
template void pair_weighted_divergence<3>(const ParticleSet<3>&, const NeighborList&, const Kernel&, double,
                                          const std::vector<Mat<3>>&, const std::vector<Vec<3>>&,
                                          std::vector<double>&, bool);

}  // namespace mpsdem
