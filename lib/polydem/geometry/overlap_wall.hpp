// Overlap of a body with a rigid wall: the half-plane {x : n . x >= c}, n
// pointing out of the domain into the wall.
//
// The normal is n (from the body into the wall, as "from i to j"). For a
// polygon the overlap is the part beyond the wall line (exact clipping); its
// chord lies on the wall line between the two crossings and the contact point
// is the chord's middle; depth is the deepest vertex's distance beyond the
// line. For a disc, depth = r - (distance from the centre to the line), the
// contact point is the middle of the overlap along n, and the area is the
// circular segment (computed only with want_area).
#pragma once

#include "polydem/geometry/contact_geometry.hpp"
#include "polydem/geometry/shape.hpp"

namespace polydem {

/// A body at transform x against the wall, the half-plane {p : n . p >= c}
/// with n the unit normal pointing out of the domain (above); the contact's
/// normal is n, from the body into the wall.
ContactGeometry overlap_wall(const Shape& body, const Transform& x, const Vec2& n, double c,
                             bool want_area = true);

}  // namespace polydem
