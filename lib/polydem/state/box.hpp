// Box: the simulation domain and what happens at its edges.
//
// - open: no boundary (two-body tests, angular momentum checks);
// - periodic: a rectangle whose opposite sides are identified (paper section 2,
//   fig. 2). A particle interacts with the images of the others; polydem uses
//   the minimum image, which is exact when every side is at least twice the
//   largest interaction range (twice the sum of the two largest bounding
//   radii): then at most one image of a particle can touch another, so the
//   paper's virtual particles, corners included, reduce to the nearest image.
//   Boxes smaller than that are refused (require_minimum_image).
// - walls: the rectangle's sides are rigid, immobile half-planes.
#pragma once

#include "polydem/core/types.hpp"

#include <cmath>
#include <cstdint>

namespace polydem {

/// What happens at the box's edges (above).
enum class BoundaryKind : std::uint8_t { open, periodic, walls };

/// The simulation domain (above): open, periodic or walled.
struct Box {
  BoundaryKind kind = BoundaryKind::open;  ///< what happens at the edges
  Vec2 lower = Vec2::Zero();  ///< lower-left corner [m] (periodic, walls)
  Vec2 size = Vec2::Zero();   ///< side lengths [m] (periodic, walls)

  /// No boundary.
  static Box open() { return {}; }
  /// A periodic lx x ly box [m] from `lower`. Throws InvalidArgument unless
  /// both sides are finite and > 0.
  static Box periodic(double lx, double ly, const Vec2& lower = Vec2::Zero());
  /// A walled lx x ly box [m] from `lower` (the same checks).
  static Box walls(double lx, double ly, const Vec2& lower = Vec2::Zero());

  /// Whether the box is periodic.
  bool is_periodic() const { return kind == BoundaryKind::periodic; }
  /// Its area [m^2] (0 for an open box).
  double area() const { return size.x() * size.y(); }

  /// The periodic image of d nearest to zero (periodic boxes only).
  Vec2 minimum_image(const Vec2& d) const {
    return {d.x() - size.x() * std::nearbyint(d.x() / size.x()),
            d.y() - size.y() * std::nearbyint(d.y() / size.y())};
  }
  /// Moves p into [lower, lower + size) and counts the crossings in ix, iy
  /// (periodic boxes only). A point more than 10^6 box lengths out (only a
  /// blown-up state gets there in a step) becomes NaN: its image count would
  /// overflow and its place in the box is lost to round-off, and the step's
  /// finiteness guard then stops the run with its diagnosis.
  void wrap(double& x, double& y, std::int32_t& ix, std::int32_t& iy) const {
    // Most particles are inside: one comparison per axis, inline.
    if (x >= lower.x() && x < lower.x() + size.x() && y >= lower.y() && y < lower.y() + size.y()) return;
    wrap_outside(x, y, ix, iy);
  }

  /// dx reduced to the nearest image only when it exceeds half the side:
  /// the same as minimum_image for displacements of less than a side, and
  /// nearly free when (as between steps) they are small.
  double near_image_x(double dx) const {
    return std::abs(dx) > 0.5 * size.x() ? dx - size.x() * std::nearbyint(dx / size.x()) : dx;
  }
  /// As near_image_x, along y.
  double near_image_y(double dy) const {
    return std::abs(dy) > 0.5 * size.y() ? dy - size.y() * std::nearbyint(dy / size.y()) : dy;
  }

  /// Throws InvalidArgument, naming the sizes, when a periodic box is too
  /// small for the minimum image with the given largest interaction range
  /// (sum of the two largest bounding radii) [m].
  void require_minimum_image(double interaction_range) const;

  /// wrap() of a point outside the box.
  void wrap_outside(double& x, double& y, std::int32_t& ix, std::int32_t& iy) const;
};

}  // namespace polydem
