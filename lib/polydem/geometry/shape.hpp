// Shape: one of the kinds polydem simulates, and the single dispatch on a pair
// of kinds (Box2D's table of collide functions; the reversed pair is served by
// flipping the forward one).
#pragma once

#include "polydem/core/tolerances.hpp"
#include "polydem/geometry/contact_geometry.hpp"
#include "polydem/geometry/disc.hpp"
#include "polydem/geometry/polygon.hpp"

#include <cstdint>
#include <variant>

namespace polydem {

/// What a Shape is.
enum class ShapeKind : std::uint8_t { disc = 0, polygon = 1 };
/// The number of ShapeKind values (the pair dispatch's table size).
inline constexpr int kShapeKindCount = 2;

/// A particle's shape: a disc or a convex polygon.
class Shape {
 public:
  /// A disc (implicit by design: a Disc is a Shape).
  Shape(Disc d) : s_(std::move(d)) {}                   // NOLINT: implicit by design
  /// A polygon (implicit by design).
  Shape(ConvexPolygon p) : s_(std::move(p)) {}          // NOLINT: implicit by design

  /// Which of the two it is.
  ShapeKind kind() const { return static_cast<ShapeKind>(s_.index()); }
  /// The disc (kind() must be disc).
  const Disc& disc() const { return std::get<Disc>(s_); }
  /// The polygon (kind() must be polygon).
  const ConvexPolygon& polygon() const { return std::get<ConvexPolygon>(s_); }

  double area() const;                    ///< [m^2]
  double second_moment() const;           ///< polar, about the centroid [m^4]
  double bounding_radius() const;         ///< [m]
  /// Long axis in the body frame [rad]; 0 for discs and regular polygons.
  double principal_axis_angle() const;

 private:
  std::variant<Disc, ConvexPolygon> s_;  // order matches ShapeKind
};

/// The point of the shape, turned by `rotation` about its centroid, that lies
/// farthest along `direction` (a support point), relative to the centroid [m].
Vec2 support_point(const Shape& shape, const Rot& rotation, const Vec2& direction);

/// Contact geometry of shape a at pose pa with shape b at pose pb, whatever
/// their kinds; normal from a to b. want_area only matters for discs (a
/// polygon pair's area is a by-product of its normal).
ContactGeometry collide(const Shape& a, const Transform& xa, const Shape& b, const Transform& xb,
                        const GeometryTolerances& tol = {}, bool want_area = true);
/// The same with poses.
inline ContactGeometry collide(const Shape& a, const Pose& pa, const Shape& b, const Pose& pb,
                               const GeometryTolerances& tol = {}, bool want_area = true) {
  return collide(a, Transform(pa), b, Transform(pb), tol, want_area);
}

}  // namespace polydem
