#include "polydem/geometry/separation.hpp"

#include "polydem/geometry/overlap_polygon_polygon.hpp"

#include <algorithm>
#include <cmath>

namespace polydem {

double support_extent(const Shape& s, const Vec2& u) {
  if (s.kind() == ShapeKind::disc) return s.disc().radius();
  double h = -INFINITY;
  for (const Vec2& v : s.polygon().vertices()) h = std::max(h, u.dot(v));
  return h;
}

namespace {

// The best gap along the edge normals of polygon a towards a disc of radius
// r at offset d: n . d - offset_e - r.
double face_gap_to_disc(const ConvexPolygon& a, const Rot& ra, double r, const Vec2& d) {
  const Vec2 d_body = ra.apply_inverse(d);
  const auto normals = a.normals();
  const auto offsets = a.offsets();
  double best = -INFINITY;
  for (std::size_t e = 0; e < normals.size(); ++e) best = std::max(best, normals[e].dot(d_body) - offsets[e]);
  return best - r;
}

}  // namespace

double separation_bound(const Shape& a, const Transform& xa, const Shape& b, const Transform& xb) {
  const Vec2 d = xb.position - xa.position;
  const double dist = d.norm();
  double best = -INFINITY;
  if (dist > 0.0) {
    const Vec2 u = d / dist;
    best = dist - support_extent(a, xa.rotation.apply_inverse(u)) - support_extent(b, xb.rotation.apply_inverse(-u));
  }
  const bool pa = a.kind() == ShapeKind::polygon, pb = b.kind() == ShapeKind::polygon;
  if (pa && pb) return std::max(best, separating_axis_gap(a.polygon(), xa, b.polygon(), xb));
  if (pa) best = std::max(best, face_gap_to_disc(a.polygon(), xa.rotation, b.disc().radius(), d));
  if (pb) best = std::max(best, face_gap_to_disc(b.polygon(), xb.rotation, a.disc().radius(), -d));
  return best;
}

}  // namespace polydem
