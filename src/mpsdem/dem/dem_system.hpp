#pragma once
// DEM contact between bodies and fixed walls (and between bodies), summed on the bodies as
// eq. 12-13. DEM particles are particles of the ParticleSet that also take part in contact:
// - on a body: spheres of radius r (default l0/2) moving rigidly with it;
// - on a fixed wall: flat panels (the wall particle, its normal and its share of the wall's
//   length) at the particle's radius r in front of it, so that a body slides on a smooth surface
//   instead of over a row of bumps. A sphere of radius a touches a panel at a + r from its particle.
// The tangential spring of each contact pair is kept across sub-steps and reset on separation.
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "mpsdem/bodies/rigid_body.hpp"
#include "mpsdem/dem/contact_law.hpp"

namespace mpsdem {

// A flat piece of fixed wall taking part in contact: centred on a wall particle, with the normal
// of the flat part it lies on and its extent along that part, [lo, hi) on each tangent axis
// (tangent axes follow from the normal alone: see panel_coordinates). A particle at a corner of
// the wall carries one panel per flat part meeting there, each reaching only to the corner, so a
// sphere in a corner touches both faces and a sphere sliding along one face never meets a tilted
// corner panel.
template <int D>
struct DemPanel {
  std::uint32_t particle;  // index in the ParticleSet (the panel's centre)
  int material;
  std::uint32_t surface;   // panels on one flat part of a wall share an id: the pair history
                           // survives sliding from panel to panel
  Vec<D> normal;           // unit, into the fluid
  Vec<D - 1> lo, hi;       // [m] extent along the tangent axes, relative to the centre
};

// Tangent coordinates of offset t on a panel of normal n (2D: one axis, 3D: two).
template <int D>
Vec<D - 1> panel_coordinates(const Vec<D>& t, const Vec<D>& n);

template <int D>
struct DemSphere {
  std::uint32_t body;  // body index
  Vec<D> local;        // centre in the body frame, relative to the centre of mass [m]
  double radius;       // [m]
  int material;
};

// Per body, for one sub-step.
struct DemStats {
  std::size_t contacts = 0;       // active contact pairs
  std::size_t body_contacts = 0;  // of those, pairs with another body's DEM particles
  double max_overlap = 0.0;       // largest overlap [m]
};

template <int D>
class DemSystem {
 public:
  DemSystem() = default;
  DemSystem(double radius, std::vector<DemPanel<D>> panels, std::vector<DemSphere<D>> spheres,
            std::map<std::pair<int, int>, ContactParameters> pairs, std::vector<std::string> materials);

  bool empty() const { return spheres_.empty(); }
  double radius() const { return radius_; }

  // Candidate pairs for the coming fluid step: everything within the contact distance plus a
  // margin `reach` [m] (the farthest any DEM particle can travel before the next call).
  void prepare(const ParticleSet<D>& ps, const std::vector<RigidBody<D>>& bodies, double reach);

  // Contact forces at the bodies' current states, summed per body into normal and tangential
  // wrenches (about each body's centre of mass); updates the pair histories.
  void forces(const ParticleSet<D>& ps, const std::vector<RigidBody<D>>& bodies, double dt,
              std::vector<Wrench<D>>& normal, std::vector<Wrench<D>>& tangential, std::vector<DemStats>& stats);

  // Largest overlap of any body sphere with a panel or another sphere, at the current states
  // (used to place bodies at the contact distance at start-up).
  std::vector<Vec<D>> initial_separation(const ParticleSet<D>& ps, const std::vector<RigidBody<D>>& bodies);

  // The contact histories (for checkpoints): key -> tangential spring.
  const std::unordered_map<std::uint64_t, Vec<D>>& history() const { return history_; }
  std::unordered_map<std::uint64_t, Vec<D>>& history() { return history_; }

  const std::vector<DemPanel<D>>& panels() const { return panels_; }
  const std::vector<DemSphere<D>>& spheres() const { return spheres_; }
  const ContactParameters& parameters(int a, int b) const;
  bool has_pair(int a, int b) const { return pairs_.count(std::minmax(a, b)) > 0; }

 private:
  double radius_ = 0.0;
  std::vector<DemPanel<D>> panels_;
  std::vector<DemSphere<D>> spheres_;
  std::map<std::pair<int, int>, ContactParameters> pairs_;
  std::vector<std::string> materials_;
  // Candidates: (sphere, panel) and (sphere, sphere) index pairs.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> sphere_panel_, sphere_sphere_;
  bool on_panel(const DemPanel<D>& pn, const Vec<D>& offset, double& along) const;
  std::unordered_map<std::uint64_t, Vec<D>> history_;
};

}  // namespace mpsdem
