// Overlaps involving discs: disc-disc and polygon-disc.
//
// Disc laws work with the overlap depth delta (linear spring-dashpot, Hertz),
// so depth and normal are always computed; the area costs more (a lens
// formula, or a sum over the polygon's edges) and is computed only when
// asked for with want_area (else ContactGeometry::area stays 0).
//
// Contact point: the middle of the overlap along the normal, halfway between
// the deepest points of the two bodies (for discs: at r_i - delta/2 from
// centre i, the usual DEM choice; it lies on the centre line, so only its
// distance from each centre, the lever arm of tangential forces, matters).
#pragma once

#include "polydem/geometry/contact_geometry.hpp"
#include "polydem/geometry/disc.hpp"
#include "polydem/geometry/polygon.hpp"

namespace polydem {

/// Disc a (radius ra, centre pa) against disc b. Normal from a to b; where the
/// centres coincide it is the world x axis (normal_source body_axis).
ContactGeometry overlap_disc_disc(const Disc& a, const Vec2& ca, const Disc& b, const Vec2& cb,
                                  bool want_area = true);
/// The same with poses (only the positions matter).
inline ContactGeometry overlap_disc_disc(const Disc& a, const Pose& pa, const Disc& b,
                                         const Pose& pb, bool want_area = true) {
  return overlap_disc_disc(a, pa.position, b, pb.position, want_area);
}

/// Polygon a against disc b. Normal from a to b: from the polygon's closest
/// boundary point to the disc centre, or, with the centre inside the
/// polygon, the outward normal of the face nearest to it.
ContactGeometry overlap_polygon_disc(const ConvexPolygon& a, const Transform& xa, const Disc& b,
                                     const Vec2& cb, bool want_area = true);
/// The same with poses.
inline ContactGeometry overlap_polygon_disc(const ConvexPolygon& a, const Pose& pa, const Disc& b,
                                            const Pose& pb, bool want_area = true) {
  return overlap_polygon_disc(a, Transform(pa), b, pb.position, want_area);
}

/// Area of the circular segment of height h in a disc of radius r [m^2]
/// (accurate for small h: no cancellation).
double circular_segment_area(double r, double h);

/// Area of a lens: the intersection of discs of radii r1, r2 whose centres
/// are a distance dist apart [m^2]. Accurate for overlaps down to round-off
/// (no cancellation in the segment heights).
double lens_area(double r1, double r2, double dist);

/// Area of the intersection of the disc of radius r centred at c with the
/// convex polygon with the given counter-clockwise vertices [m^2] (exact sum
/// of signed triangle-or-sector pieces over the edges).
double disc_polygon_area(const Vec2& c, double r, std::span<const Vec2> vertices);

}  // namespace polydem
