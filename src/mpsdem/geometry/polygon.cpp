#include "mpsdem/geometry/polygon.hpp"

#include <algorithm>
#include <cmath>

namespace mpsdem {

double polygon_area(const std::vector<Vec<2>>& poly) {
  double a = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) a += cross(poly[i], poly[(i + 1) % poly.size()]);
  return 0.5 * a;
}

double distance_to_segment(const Vec<2>& p, const Vec<2>& a, const Vec<2>& b) {
  const Vec<2> ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool near_polygon_outline(const std::vector<Vec<2>>& poly, const Vec<2>& p, double tol) {
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    if (distance_to_segment(p, poly[j], poly[i]) <= tol) return true;
  }
  return false;
}

bool point_in_polygon(const std::vector<Vec<2>>& poly, const Vec<2>& p, double tol) {
  if (near_polygon_outline(poly, p, tol)) return true;
  bool inside = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec<2>& a = poly[i];
    const Vec<2>& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

bool segments_cross(const Vec<2>& a, const Vec<2>& b, const Vec<2>& c, const Vec<2>& d) {
  const double scale = std::max((b - a).norm(), (d - c).norm());
  const double eps = 1e-12 * scale * scale;
  const double d1 = cross(Vec<2>(b - a), Vec<2>(c - a));
  const double d2 = cross(Vec<2>(b - a), Vec<2>(d - a));
  const double d3 = cross(Vec<2>(d - c), Vec<2>(a - c));
  const double d4 = cross(Vec<2>(d - c), Vec<2>(b - c));
  return ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) &&
         ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps));
}

PolygonMass polygon_mass(const std::vector<Vec<2>>& poly) {
  // Green's theorem over the edges, about the origin, then shifted to the centroid.
  double a = 0.0, jz = 0.0, sxx = 0.0, syy = 0.0, sxy = 0.0;
  Vec<2> c = Vec<2>::Zero();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec<2>& p = poly[i];
    const Vec<2>& q = poly[(i + 1) % poly.size()];
    const double w = cross(p, q);
    a += 0.5 * w;
    c += (p + q) * w / 6.0;
    jz += w * (p.squaredNorm() + p.dot(q) + q.squaredNorm()) / 12.0;
    sxx += w * (p.x() * p.x() + p.x() * q.x() + q.x() * q.x()) / 12.0;
    syy += w * (p.y() * p.y() + p.y() * q.y() + q.y() * q.y()) / 12.0;
    sxy += w * (p.x() * q.y() + 2.0 * p.x() * p.y() + 2.0 * q.x() * q.y() + q.x() * p.y()) / 24.0;
  }
  c /= a;
  PolygonMass m;
  m.area = std::abs(a);
  m.centroid = c;
  // Orientation flips the sign of a and of the moments together.
  const double sign = a < 0.0 ? -1.0 : 1.0;
  m.polar_moment = std::abs(jz) - m.area * c.squaredNorm();
  m.second_moment << sign * sxx - m.area * c.x() * c.x(), sign * sxy - m.area * c.x() * c.y(),
      sign * sxy - m.area * c.x() * c.y(), sign * syy - m.area * c.y() * c.y();
  return m;
}

}  // namespace mpsdem
