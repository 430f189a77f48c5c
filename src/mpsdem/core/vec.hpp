#pragma once
// Fixed-size vectors for dimension-generic code (D = 2 or 3).
#include <Eigen/Core>
#include <cstdint>

namespace mpsdem {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

template <int D>
using Mat = Eigen::Matrix<double, D, D>;

template <int D>
using IVec = Eigen::Matrix<int, D, 1>;

// Angular quantities: a scalar in 2D (rotation about z), a vector in 3D.
template <int D>
struct AngularTraits;
template <>
struct AngularTraits<2> {
  using Type = double;
  static constexpr int dofs = 1;
};
template <>
struct AngularTraits<3> {
  using Type = Vec<3>;
  static constexpr int dofs = 3;
};
template <int D>
using Angular = typename AngularTraits<D>::Type;

// 2D cross product of vectors gives the z component; omega x r for scalar omega.
inline double cross(const Vec<2>& a, const Vec<2>& b) { return a.x() * b.y() - a.y() * b.x(); }
inline Vec<3> cross(const Vec<3>& a, const Vec<3>& b) { return a.cross(b); }
inline Vec<2> cross(double w, const Vec<2>& r) { return Vec<2>(-w * r.y(), w * r.x()); }

// Whether x lies in the closed box [lo, hi] (componentwise).
template <int D>
bool in_box(const Vec<D>& x, const Vec<D>& lo, const Vec<D>& hi) {
  return (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all();
}

// Magnitude of an angular velocity (2D: the z component's absolute value).
inline double angular_norm(double w) { return w < 0.0 ? -w : w; }
inline double angular_norm(const Vec<3>& w) { return w.norm(); }

template <int D>
Angular<D> zero_angular() {
  if constexpr (D == 2) {
    return 0.0;
  } else {
    return Vec<3>::Zero();
  }
}

}  // namespace mpsdem
