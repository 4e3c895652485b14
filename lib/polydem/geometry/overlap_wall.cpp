#include "polydem/geometry/overlap_wall.hpp"

#include "polydem/geometry/clip.hpp"
#include "polydem/geometry/overlap_disc.hpp"

#include <algorithm>
#include <cstdint>
#include <cmath>

namespace polydem {

namespace {

ContactGeometry wall_polygon(const ConvexPolygon& poly, const Transform& x, const Vec2& n, double c) {
  // Work relative to the centroid, in world axes: the wall is n . y >= c'.
  const double cl = c - n.dot(x.position);
  if (poly.bounding_radius() <= cl) return {};
  // The clipping core's arrays directly (clip_by_half_plane would copy the
  // polygon in and out); the same operations, so the same bits.
  detail::ClipLoop in, out;
  in.count = poly.size();
  double deepest = -INFINITY;
  for (int k = 0; k < poly.size(); ++k) {
    const Vec2 v = x.rotation.apply(poly.vertex(k));
    in.x[k] = v.x();
    in.y[k] = v.y();
    in.owner[k] = static_cast<std::uint8_t>(EdgeOwner::second);
    deepest = std::max(deepest, n.dot(v) - cl);
  }
  if (deepest <= 0.0) return {};
  in.close();
  detail::clip_loop_half_plane(in, -n.x(), -n.y(), -cl, 0.0, out);
  const int m = out.count;
  if (m < 3) return {};
  // The shoelace sum about the first vertex, as signed_area.
  const Vec2 o(out.x[0], out.y[0]);
  double twice = 0.0;
  for (int k = 1; k + 1 < m; ++k)
    twice += cross(Vec2(out.x[k], out.y[k]) - o, Vec2(out.x[k + 1], out.y[k + 1]) - o);
  const double area = 0.5 * twice;
  if (!(area > 0.0)) return {};
  // The wall's share of the boundary is the chord; its middle the contact point.
  Vec2 a = Vec2::Zero(), b = Vec2::Zero();
  bool found = false;
  for (int k = 0; k < m; ++k)
    if (out.owner[k] == static_cast<std::uint8_t>(EdgeOwner::first)) {
      a = Vec2(out.x[k], out.y[k]);
      b = Vec2(out.x[k + 1], out.y[k + 1]);  // the loop is closed: k + 1 = m is vertex 0
      found = true;
    }
  ContactGeometry g;
  g.touching = true;
  g.area = area;
  g.depth = deepest;
  g.normal = n;
  g.tangent = perp_ccw(n);
  g.arm_i = found ? Vec2(0.5 * (a + b)) : Vec2(cl * n);
  g.arm_j = g.arm_i + x.position;  // the wall's "centre" is the origin
  g.chord_length = (b - a).norm();
  g.crossings = found ? 2 : 0;
  g.normal_source = NormalSource::chord;
  return g;
}

ContactGeometry wall_disc(const Disc& disc, const Transform& x, const Vec2& n, double c, bool want_area) {
  const double dist = c - n.dot(x.position);  // centre to wall line, positive inside the domain
  const double r = disc.radius();
  const double depth = r - dist;
  if (depth <= 0.0) return {};
  ContactGeometry g;
  g.touching = true;
  g.depth = depth;
  g.normal = n;
  g.tangent = perp_ccw(n);
  g.arm_i = 0.5 * (dist + r) * n;
  g.arm_j = g.arm_i + x.position;
  g.chord_length = depth < 2 * r ? 2.0 * std::sqrt(depth * (2.0 * r - depth)) : 0.0;
  g.crossings = 2;
  g.normal_source = NormalSource::chord;
  if (want_area) g.area = circular_segment_area(r, depth);
  return g;
}

}  // namespace

ContactGeometry overlap_wall(const Shape& body, const Transform& x, const Vec2& n, double c, bool want_area) {
  return body.kind() == ShapeKind::polygon ? wall_polygon(body.polygon(), x, n, c)
                                           : wall_disc(body.disc(), x, n, c, want_area);
}

}  // namespace polydem
