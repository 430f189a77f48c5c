#include "mpsdem/mps/gradient_correction.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace mpsdem {

template <int D>
void moment_matrix_correction(const ParticleSet<D>& ps, const NeighborList& near, const Kernel& w, double n0,
                              std::vector<Mat<D>>& correction) {
  const std::size_t fb = ps.fluid_begin;
  const std::size_t nf = ps.size() - fb;
  correction.resize(nf);
  const double c = D / n0;
#pragma omp parallel for schedule(static)
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t i = fb + f;
    Mat<D> m = Mat<D>::Zero();
    for (std::uint32_t j : near.of(i)) {
      const Vec<D> rij = ps.x[j] - ps.x[i];
      const double d2 = rij.squaredNorm();
      const double wij = w(std::sqrt(d2));
      if (wij > 0.0) m.noalias() += (c * wij / d2) * rij * rij.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Mat<D>> eig(m);
    Vec<D> inverse = eig.eigenvalues();
    for (int k = 0; k < D; ++k) inverse[k] = 1.0 / std::max(inverse[k], kMomentMatrixFloor);
    correction[f] = eig.eigenvectors() * inverse.asDiagonal() * eig.eigenvectors().transpose();
  }
}

template void moment_matrix_correction<2>(const ParticleSet<2>&, const NeighborList&, const Kernel&, double,
                                          std::vector<Mat<2>>&);
template void moment_matrix_correction<3>(const ParticleSet<3>&, const NeighborList&, const Kernel&, double,
                                          std::vector<Mat<3>>&);

}  // namespace mpsdem
