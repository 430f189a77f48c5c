#pragma once
// Plane polygon and segment predicates (2D).
#include <vector>

#include "mpsdem/core/vec.hpp"

namespace mpsdem {

// Signed area (> 0 for counter-clockwise vertices).
double polygon_area(const std::vector<Vec<2>>& poly);

// Inside or within `tol` of the boundary.
bool point_in_polygon(const std::vector<Vec<2>>& poly, const Vec<2>& p, double tol);

double distance_to_segment(const Vec<2>& p, const Vec<2>& a, const Vec<2>& b);

// Within tol of the closed polygon's outline, on either side.
bool near_polygon_outline(const std::vector<Vec<2>>& poly, const Vec<2>& p, double tol);

// True when the open segments ab and cd cross at a single interior point (touching is not crossing).
bool segments_cross(const Vec<2>& a, const Vec<2>& b, const Vec<2>& c, const Vec<2>& d);

// Exact mass properties of a uniform polygon of unit density: area, centroid, polar second moment
// about the centroid (m^4 per metre of width).
struct PolygonMass {
  double area;
  Vec<2> centroid;
  double polar_moment;
  Mat<2> second_moment;  // [[int x^2, int x y], [int x y, int y^2]] dA about the centroid (m^4)
};
PolygonMass polygon_mass(const std::vector<Vec<2>>& poly);

}  // namespace mpsdem
