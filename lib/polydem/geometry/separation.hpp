// Separation: a cheap lower bound on the distance between two shapes.
//
// For any unit axis n, the gap between the shapes' projections on n,
//   n . (c_b - c_a) - h_a(n) - h_b(-n)      (h: support function about the centroid),
// is no larger than their distance, so the largest gap over a few axes is a
// lower bound on it (the separating axis theorem: for convex shapes the
// bound is positive exactly when they are apart, and the edge normals are
// the axes that attain it for polygons in face-to-face approach). The axes
// tried: every edge normal of a polygon and the line of centres. Exact for
// two discs. Activity-aware stepping uses it to schedule when a pair can
// first touch.
#pragma once

#include "polydem/geometry/shape.hpp"

namespace polydem {

/// A lower bound on the distance [m] between shape a at pose xa and shape b
/// at xb; <= 0 when they may overlap (its value is then no depth).
double separation_bound(const Shape& a, const Transform& xa, const Shape& b, const Transform& xb);

/// The shape's extent from its centroid along the unit vector u, given in
/// its body frame [m] (its support function).
double support_extent(const Shape& s, const Vec2& u_body);

}  // namespace polydem
