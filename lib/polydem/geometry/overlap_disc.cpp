#include "polydem/geometry/overlap_disc.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace polydem {

namespace {

// Area of a circular segment of height h in a circle of radius r:
// r^2 (theta - sin theta) / 2 with theta the central angle. For small theta a
// series avoids the cancellation in theta - sin theta.
double segment_area_impl(double r, double h) {
  if (h <= 0.0) return 0.0;
  if (h >= 2.0 * r) return M_PI * r * r;
  const double theta = 2.0 * std::atan2(std::sqrt(h * (2.0 * r - h)), r - h);
  double f;
  if (theta < 1e-2) {
    const double t2 = theta * theta;
    f = theta * t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0));
  } else {
    f = theta - std::sin(theta);
  }
  return 0.5 * r * r * f;
}

// Signed area of the disc of radius r at the origin intersected with the
// triangle (0, p, q).
double disc_triangle_area(const Vec2& p, const Vec2& q, double r) {
  const Vec2 d = q - p;
  const double a = d.squaredNorm();
  if (a == 0.0) return 0.0;
  // |p + t d|^2 = r^2  ->  a t^2 + 2 b t + c = 0
  const double b = p.dot(d);
  const double c = p.squaredNorm() - r * r;
  // Split the segment where it crosses the circle. A piece is inside when
  // each of its ends is a crossing or an inside end point: judged by the end
  // points, not a midpoint, so that a tangent edge counts as outside.
  double ts[4] = {0.0, 1.0, 1.0, 1.0};
  bool crossing[4] = {false, false, false, false};
  int nt = 1;
  const double disc = b * b - a * c;
  if (disc > 0.0) {
    const double s = std::sqrt(disc);
    // Stable roots of the quadratic.
    const double qq = -(b + std::copysign(s, b));
    double t1 = qq / a, t2 = (qq != 0.0) ? c / qq : t1;
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > 0.0 && t1 < 1.0) { crossing[nt] = true; ts[nt++] = t1; }
    if (t2 > 0.0 && t2 < 1.0) { crossing[nt] = true; ts[nt++] = t2; }
  }
  ts[nt++] = 1.0;
  const double r2 = r * r;
  auto inside_end = [&](int k) { return crossing[k] || (p + ts[k] * d).squaredNorm() <= r2; };
  double area = 0.0;
  for (int k = 0; k + 1 < nt; ++k) {
    const Vec2 u = p + ts[k] * d;
    const Vec2 v = p + ts[k + 1] * d;
    if (inside_end(k) && inside_end(k + 1)) {
      area += 0.5 * cross(u, v);
    } else {
      area += 0.5 * r2 * std::atan2(cross(u, v), u.dot(v));
    }
  }
  return area;
}

ContactGeometry finish(const Vec2& n, double depth, const Vec2& arm_i, const Vec2& arm_j,
                       double chord, double area, NormalSource src) {
  ContactGeometry g;
  g.touching = true;
  g.depth = depth;
  g.normal = n;
  g.tangent = perp_ccw(n);
  g.arm_i = arm_i;
  g.arm_j = arm_j;
  g.chord_length = chord;
  g.crossings = 2;
  g.area = area;
  g.normal_source = src;
  return g;
}

}  // namespace

double circular_segment_area(double r, double h) { return segment_area_impl(r, h); }

double lens_area(double r1, double r2, double dist) {
  const double delta = r1 + r2 - dist;
  if (delta <= 0.0) return 0.0;
  if (dist <= std::abs(r1 - r2)) {
    const double rmin = std::min(r1, r2);
    return M_PI * rmin * rmin;
  }
  // Segment heights, factored so that no difference of near-equal numbers occurs.
  const double h1 = delta * (r2 + dist - r1) / (2.0 * dist);
  const double h2 = delta * (r1 + dist - r2) / (2.0 * dist);
  return segment_area_impl(r1, h1) + segment_area_impl(r2, h2);
}

double disc_polygon_area(const Vec2& c, double r, std::span<const Vec2> v) {
  double area = 0.0;
  const std::size_t n = v.size();
  for (std::size_t k = 0; k < n; ++k) area += disc_triangle_area(v[k] - c, v[(k + 1) % n] - c, r);
  return std::max(0.0, area);
}

ContactGeometry overlap_disc_disc(const Disc& a, const Vec2& ca, const Disc& b, const Vec2& cb,
                                  bool want_area) {
  const Vec2 d = cb - ca;
  const double ra = a.radius(), rb = b.radius();
  const double rsum = ra + rb;
  const double dist2 = d.squaredNorm();
  if (dist2 >= rsum * rsum) return {.gap = std::sqrt(dist2) - rsum};
  const double dist = std::sqrt(dist2);
  const double delta = rsum - dist;
  Vec2 n(1.0, 0.0);
  NormalSource src = NormalSource::body_axis;
  if (dist > 0.0) {
    n = d / dist;
    src = NormalSource::center_line;
  }
  const Vec2 arm_i = (ra - 0.5 * delta) * n;
  // Chord of the lens: half-length from the segment height of disc a.
  const double h = dist > 0.0 ? delta * (rb + dist - ra) / (2.0 * dist) : 0.0;
  const double chord = dist > std::abs(ra - rb) ? 2.0 * std::sqrt(std::max(0.0, h * (2.0 * ra - h))) : 0.0;
  return finish(n, delta, arm_i, arm_i - d, chord, want_area ? lens_area(ra, rb, dist) : 0.0, src);
}

ContactGeometry overlap_polygon_disc(const ConvexPolygon& a, const Transform& xa, const Disc& b,
                                     const Vec2& cb, bool want_area) {
  const Vec2 d = cb - xa.position;
  const double r = b.radius();
  const double reach = a.bounding_radius() + r;
  if (d.squaredNorm() >= reach * reach) return {.gap = d.norm() - reach};  // bounding circles apart
  const Rot& ra = xa.rotation;
  const Vec2 c = ra.apply_inverse(d);  // disc centre in the polygon's frame

  const auto nrm = a.normals();
  const auto off = a.offsets();
  const int nv = a.size();
  int face = 0;
  double smax = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < nv; ++k) {
    const double s = nrm[k].dot(c) - off[k];
    if (s > smax) {
      smax = s;
      face = k;
    }
  }
  if (smax >= r) return {.gap = smax - r};  // a face's line separates them

  Vec2 q = Vec2::Zero(), n = Vec2::Zero();
  double dist = 0.0;
  if (smax <= 0.0) {
    // Centre inside: nearest face.
    n = nrm[face];
    q = c - smax * n;
    dist = smax;  // signed: negative inside
  } else {
    // Centre outside: closest point of the boundary (a face or a vertex).
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < nv; ++k) {
      const Vec2& p0 = a.vertex(k);
      const Vec2 e = a.vertex((k + 1) % nv) - p0;
      const double t = std::clamp((c - p0).dot(e) / e.squaredNorm(), 0.0, 1.0);
      const Vec2 p = p0 + t * e;
      const double d2 = (c - p).squaredNorm();
      if (d2 < best) {
        best = d2;
        q = p;
      }
    }
    dist = std::sqrt(best);
    if (dist >= r) return {.gap = dist - r};
    n = (c - q) / dist;
  }
  const double delta = r - dist;
  const Vec2 mid = 0.5 * (q + (c - r * n));
  const double chord = 2.0 * std::sqrt(std::max(0.0, delta * (2.0 * r - delta)));
  const double area = want_area ? disc_polygon_area(c, r, a.vertices()) : 0.0;
  const Vec2 arm_i = ra.apply(mid);
  return finish(ra.apply(n), delta, arm_i, arm_i - d, chord, area, NormalSource::chord);
}

}  // namespace polydem
