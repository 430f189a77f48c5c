#include "mpsdem/bodies/hydrodynamic_loads.hpp"

#include <cmath>

namespace mpsdem {

template <int D>
std::vector<Wrench<D>> pressure_loads(const ParticleSet<D>& ps, const std::vector<RigidBody<D>>& bodies) {
  std::vector<Wrench<D>> out(bodies.size());
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const auto& body = bodies[b];
    const Mat<D> r = body.rotation();
    for (std::size_t i = body.begin; i < body.end; ++i) {
      if (ps.kind[i] != Kind::Wall) continue;
      // Eq. 14: F = -sum p n ds (n out of the body, ds the particle's share of the outline);
      // eq. 15: T = -sum r_G x (p n ds).
      const Vec<D> f = -ps.p[i] * (r * body.local_panel[i - body.begin]);
      out[b].force += f;
      out[b].moment += cross(Vec<D>(ps.x[i] - body.state.position), f);
    }
  }
  return out;
}

template <int D>
std::vector<Wrench<D>> viscous_loads(const ParticleSet<D>& ps, const typename NeighborSearch<D>::Within& nbrs,
                                     const std::vector<RigidBody<D>>& bodies, const MpsParameters<D>& params) {
  std::vector<Wrench<D>> out(bodies.size());
  if (params.viscosity == 0.0) return out;
  const auto& lc = params.laplacian_constants;
  // Force on fluid particle i from body particle j: rho V nu 2d/(n0 lambda) (u_j - u_i) W_ij, with
  // V the particle volume; the body receives the opposite. Summed over the body's particles (few) and their
  // fluid neighbours.
  const double c = params.density * params.particle_volume() * params.viscosity * 2.0 * D / (lc.n0 * lc.lambda);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    for (std::size_t j = bodies[b].begin; j < bodies[b].end; ++j) {
      if (ps.kind[j] == Kind::Fluid) continue;
      nbrs.visit(j, [&](std::uint32_t i) {
        if (ps.kind[i] != Kind::Fluid) return;
        const double w = params.w_laplacian((ps.x[j] - ps.x[i]).norm());
        if (w == 0.0) return;
        const Vec<D> f = c * w * (ps.v[i] - ps.v[j]);
        out[b].force += f;
        out[b].moment += cross(Vec<D>(ps.x[j] - bodies[b].state.position), f);
      });
    }
  }
  return out;
}

template std::vector<Wrench<2>> pressure_loads<2>(const ParticleSet<2>&, const std::vector<RigidBody<2>>&);
template std::vector<Wrench<3>> pressure_loads<3>(const ParticleSet<3>&, const std::vector<RigidBody<3>>&);
template std::vector<Wrench<2>> viscous_loads<2>(const ParticleSet<2>&, const NeighborSearch<2>::Within&,
                                                 const std::vector<RigidBody<2>>&, const MpsParameters<2>&);
template std::vector<Wrench<3>> viscous_loads<3>(const ParticleSet<3>&, const NeighborSearch<3>::Within&,
                                                 const std::vector<RigidBody<3>>&, const MpsParameters<3>&);

}  // namespace mpsdem
