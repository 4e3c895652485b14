// Overlap of two convex polygons: area, chord, normal and contact point
// (paper section 2 and fig. 1a).
//
// Definitions (body i = a, body j = b):
// - The intersection polygon is computed exactly (up to round-off) by
//   clipping b by a's edges in a's body frame.
// - Each edge of the intersection lies on a's boundary, b's boundary, or both.
//   A crossing point is where the boundary passes from a's to b's; where it
//   passes through a run of edges on both (collinear faces, paper's
//   face-to-face case), the crossing is the middle of that run, which is the
//   paper's "middle point between the corresponding closest pair of vertices".
// - The chord vector C is the sum of the intersection's edges on a's boundary
//   (edges on both count half). With two crossings, C joins them: the paper's
//   chord. In general -perp(C) is the gradient of the overlap area with
//   respect to translating b (Reynolds transport), so the normal
//   n = perp_cw(C)/|C| is the direction in which separating b fastest
//   removes overlap, for any number of crossings. It points from a to b, and
//   swapping a and b reverses it exactly when ties are counted half each way.
// - The contact point is the mean of the crossing points (for two: the
//   chord's midpoint); with none (one polygon inside the other) it is the
//   intersection's centroid.
// - depth is the intersection's largest cross-section along n (the longest
//   segment parallel to n inside it): for a vertex pushed into a face, how far
//   the vertex is below the face; for two faces pressed together, the
//   distance between them, even when the chord is slightly tilted.
// - Where |C| is below chord_min * scale the normal is undefined (one polygon
//   inside the other, identical poses, a symmetric "+" overlap). It then falls
//   back to the centre-to-centre direction and, if the centres coincide, to
//   a's body x axis; normal_source says which.
#pragma once

#include "polydem/core/tolerances.hpp"
#include "polydem/geometry/clip.hpp"
#include "polydem/geometry/contact_geometry.hpp"
#include "polydem/geometry/polygon.hpp"

#include <vector>

namespace polydem {

/// Bounding circles, then separating axes, then clipping. Not touching when
/// the overlap area is zero (polygons that only touch along an edge or at a
/// vertex are not in contact).
ContactGeometry overlap_polygon_polygon(const ConvexPolygon& a, const Transform& xa,
                                        const ConvexPolygon& b, const Transform& xb,
                                        const GeometryTolerances& tol = {});

/// The same with poses (evaluates the two rotations).
inline ContactGeometry overlap_polygon_polygon(const ConvexPolygon& a, const Pose& pa,
                                               const ConvexPolygon& b, const Pose& pb,
                                               const GeometryTolerances& tol = {}) {
  return overlap_polygon_polygon(a, Transform(pa), b, Transform(pb), tol);
}

/// Largest separation over the edge normals of both polygons [m]: > 0 means
/// separated (and is a lower bound on the distance), <= 0 means overlapping
/// or touching. +infinity-free: always finite for valid input.
double separating_axis_gap(const ConvexPolygon& a, const Transform& xa, const ConvexPolygon& b,
                           const Transform& xb);
/// The same with poses.
inline double separating_axis_gap(const ConvexPolygon& a, const Pose& pa, const ConvexPolygon& b, const Pose& pb) {
  return separating_axis_gap(a, Transform(pa), b, Transform(pb));
}

/// Everything overlap_polygon_polygon works out, in the world frame, for
/// tests, drawings and diagnostics.
struct PolygonOverlapDetail {
  ContactGeometry contact;          ///< what the contact laws see
  std::vector<Vec2> intersection;   ///< intersection polygon, counter-clockwise [m]
  std::vector<EdgeOwner> owners;    ///< owners[k]: edge intersection[k] -> [k+1]
  std::vector<Vec2> crossing_points;  ///< where the two boundaries cross [m]
};
/// The overlap of a and b with everything worked out on the way (slower than
/// overlap_polygon_polygon; same contact).
PolygonOverlapDetail overlap_polygon_polygon_detail(const ConvexPolygon& a, const Pose& pa,
                                                    const ConvexPolygon& b, const Pose& pb,
                                                    const GeometryTolerances& tol = {});

}  // namespace polydem
