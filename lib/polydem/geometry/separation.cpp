#include "polydem/geometry/separation.hpp"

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

// The best gap along the edge normals of polygon a (world normal R_a n_e,
// pointing from a towards b when it separates): n . d - offset_e - h_b(-n).
double best_face_gap(const ConvexPolygon& a, const Rot& ra, const Shape& b, const Rot& rb, const Vec2& d) {
  // The normals in b's frame: the rotation from b's frame to a's.
  const Rot a_in_b = rb.relative(ra);
  const auto normals = a.normals();
  const auto offsets = a.offsets();
  double best = -INFINITY;
  for (std::size_t e = 0; e < normals.size(); ++e) {
    const double along = ra.apply(normals[e]).dot(d) - offsets[e];
    if (along <= best) continue;  // cannot beat the best even with h_b = 0
    best = std::max(best, along - support_extent(b, -a_in_b.apply(normals[e])));
  }
  return best;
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
  if (a.kind() == ShapeKind::polygon) best = std::max(best, best_face_gap(a.polygon(), xa.rotation, b, xb.rotation, d));
  if (b.kind() == ShapeKind::polygon) best = std::max(best, best_face_gap(b.polygon(), xb.rotation, a, xa.rotation, -d));
  return best;
}

}  // namespace polydem
