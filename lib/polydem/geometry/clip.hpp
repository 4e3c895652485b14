// Exact intersection of two convex polygons by successive half-plane clipping
// (Sutherland-Hodgman), keeping for every edge of the result which polygon's
// boundary it lies on. The owners are what the contact geometry needs: the
// chord of paper fig. 1a joins the points where the boundary of the overlap
// passes from one polygon to the other.
//
// Works in one frame given by the caller (the first polygon's body frame in
// polydem), so that coordinates stay of the order of the particle size and the
// result does not depend on where the pair sits in the world.
#pragma once

#include "polydem/core/types.hpp"
#include "polydem/geometry/polygon.hpp"

#include <array>
#include <cstdint>
#include <span>

namespace polydem {

/// Which boundary an edge of an intersection polygon lies on. `both` marks an
/// edge on a line of each polygon (collinear edges, exact ties).
enum class EdgeOwner : std::uint8_t { first = 1, second = 2, both = 3 };

/// A convex polygon with at most kCapacity vertices, stored on the stack.
struct ClipPolygon {
  static constexpr int kCapacity = 2 * ConvexPolygon::kMaxVertices;  ///< the most vertices a clip of two polygons gives
  int count = 0;                             ///< vertices in use
  std::array<Vec2, kCapacity> v;             ///< vertices, counter-clockwise
  std::array<EdgeOwner, kCapacity> owner;    ///< owner[k]: edge v[k] -> v[k+1]
};

namespace detail {

/// The clipping core's polygon: coordinates in separate arrays (the loops
/// then read and write plain doubles), the first vertex repeated after the
/// last (x[count] = x[0]) so that edge k is always k -> k + 1.
struct ClipLoop {
  static constexpr int kCapacity = ClipPolygon::kCapacity;  ///< most vertices
  int count = 0;                                  ///< vertices in use
  std::array<double, kCapacity + 1> x, y;         ///< vertices, counter-clockwise, closed
  std::array<std::uint8_t, kCapacity + 1> owner;  ///< EdgeOwner bits of edge k -> k + 1
  /// Repeats the first vertex after the last (call after filling x, y; a
  /// loop of no vertices stays as it is).
  void close() {
    if (count == 0) return;
    x[static_cast<std::size_t>(count)] = x[0];
    y[static_cast<std::size_t>(count)] = y[0];
  }
};

/// clip_by_half_plane on ClipLoops: the half-plane nx x + ny y <= c.
void clip_loop_half_plane(const ClipLoop& in, double nx, double ny, double c, double snap, ClipLoop& out);

/// clip_convex on ClipLoops: `out` holds the result, closed.
void clip_loop_convex(std::span<const Vec2> first_normals, std::span<const double> first_offsets,
                      const double* x, const double* y, int count, double snap, ClipLoop& out,
                      std::uint64_t line_mask = ~std::uint64_t{0});

}  // namespace detail

/// Clips `in` by the half-plane {x : n . x <= c}, the line owned by `first`,
/// into `out` (which must not be `in`).
void clip_by_half_plane(const ClipPolygon& in, const Vec2& n, double c, double snap,
                        ClipPolygon& out);

/// Intersection of the convex polygon `second` (count vertices (x[k], y[k]),
/// counter-clockwise, in the working frame; edges owned by `second`) with the
/// half-planes {p : normals[k] . p <= offsets[k]} of the convex polygon
/// `first`. Signed distances within `snap` of a line count as on it. The
/// result may hold fewer than 3 vertices (no overlap) and zero-length edges
/// (ties). Only the lines k whose bit is set in line_mask are applied: a
/// caller that knows `second` lies strictly inside half-plane k (farther
/// than snap) may leave it out, which changes nothing but the cost.
void clip_convex(std::span<const Vec2> first_normals, std::span<const double> first_offsets,
                 const double* x, const double* y, int count, double snap, ClipPolygon& out,
                 std::uint64_t line_mask = ~std::uint64_t{0});

}  // namespace polydem
