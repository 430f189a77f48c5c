#pragma once
// Linear spring-dashpot contact with a Coulomb slider (paper eq. 9-10; Cundall & Strack 1979).
// Normal: F_n = k_n delta n - d_n (v.n) n. Tangential: a spring on the tangential displacement xi
// kept per contact pair, F_t = -k_t xi - d_t v_t, limited to mu |F_n|; when it slides, xi is
// truncated so that the spring carries exactly the Coulomb force.
#include <cmath>

#include "mpsdem/core/vec.hpp"

namespace mpsdem {

struct ContactParameters {
  double stiffness = 0.0;             // k_n [N/m] (2D: per metre of width)
  double damping = 0.0;               // d_n [N s/m], used when restitution < 0
  double restitution = -1.0;          // when >= 0: damping from e with the body's mass shared
                                      // among its active contacts (docs/theory.md)
  double tangential_stiffness = 0.0;  // k_t [N/m]
  double friction = 0.0;              // mu

  // Damping ratio zeta = -ln e / sqrt(pi^2 + ln^2 e) of a linear oscillator with restitution e.
  double damping_ratio() const {
    if (restitution <= 0.0) return 1.0;
    const double l = std::log(restitution);
    return -l / std::sqrt(M_PI * M_PI + l * l);
  }
  // The dashpot coefficient for a contact of effective mass m_eff.
  double damping_for(double m_eff) const {
    return restitution >= 0.0 ? 2.0 * damping_ratio() * std::sqrt(stiffness * m_eff) : damping;
  }
};

template <int D>
struct ContactForce {
  Vec<D> normal = Vec<D>::Zero();
  Vec<D> tangential = Vec<D>::Zero();
  bool sliding = false;
};

// Force on particle a from b. n: unit normal from b to a; overlap > 0; v: velocity of a relative
// to b; xi: the pair's tangential spring, updated in place; dt: the DEM step.
template <int D>
ContactForce<D> linear_spring_dashpot(const ContactParameters& p, double damping, double overlap,
                                      const Vec<D>& n, const Vec<D>& v, Vec<D>& xi, double dt) {
  ContactForce<D> f;
  const double vn = v.dot(n);
  const Vec<D> vt = v - vn * n;
  f.normal = (p.stiffness * overlap - damping * vn) * n;
  // Rotate the stored spring onto the current tangent plane, keeping its length.
  const double len = xi.norm();
  xi -= xi.dot(n) * n;
  const double len_t = xi.norm();
  if (len_t > 0.0) xi *= len / len_t;
  xi += dt * vt;
  Vec<D> ft = -p.tangential_stiffness * xi - damping * vt;
  const double limit = p.friction * f.normal.norm();
  const double mag = ft.norm();
  if (mag > limit) {
    ft *= mag > 0.0 ? limit / mag : 0.0;
    f.sliding = true;
    xi = p.tangential_stiffness > 0.0 ? Vec<D>(-(ft + damping * vt) / p.tangential_stiffness) : Vec<D>::Zero();
  }
  f.tangential = ft;
  return f;
}

}  // namespace mpsdem
