// Polygon-polygon overlap: analytic areas, symmetry, invariance, bounds,
// continuity, the area-gradient meaning of the normal, and every documented
// degenerate case.
#include "polydem/geometry/overlap_polygon_polygon.hpp"
#include "polydem/geometry/shapes.hpp"
#include "support/random_pairs.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace polydem;
using polydem::testing::Rng;

namespace {

double interval_overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

ContactGeometry ov(const ConvexPolygon& a, const Pose& pa, const ConvexPolygon& b, const Pose& pb) {
  return overlap_polygon_polygon(a, pa, b, pb);
}

bool finite(const ContactGeometry& c) {
  return std::isfinite(c.area) && std::isfinite(c.depth) && c.normal.allFinite() &&
         c.arm_i.allFinite() && c.arm_j.allFinite() && std::isfinite(c.chord_length);
}

// Random overlapping-ish pose of b near a.
Pose near_pose(Rng& rng, const ConvexPolygon& a, const ConvexPolygon& b) {
  const double r = a.bounding_radius() + b.bounding_radius();
  return Pose(rng.uniform(-r, r), rng.uniform(-r, r), rng.uniform(-M_PI, M_PI));
}

}  // namespace

BOOST_AUTO_TEST_SUITE(geometry_overlap_polygon_polygon)

BOOST_AUTO_TEST_CASE(aligned_rectangles_product_of_intervals) {
  Rng rng(1);
  for (int trial = 0; trial < 2000; ++trial) {
    const double l1 = rng.uniform(0.5, 5), w1 = rng.uniform(0.5, 2);
    const double l2 = rng.uniform(0.5, 5), w2 = rng.uniform(0.5, 2);
    const Vec2 c(rng.uniform(-4, 4), rng.uniform(-2, 2));
    const double flip = rng.uniform() < 0.5 ? 0.0 : M_PI;  // same axes, reversed
    const auto g = ov(rectangle(l1, w1), Pose(0, 0, 0), rectangle(l2, w2), Pose(c, flip));
    const double ax = interval_overlap(-l1 / 2, l1 / 2, c.x() - l2 / 2, c.x() + l2 / 2);
    const double ay = interval_overlap(-w1 / 2, w1 / 2, c.y() - w2 / 2, c.y() + w2 / 2);
    BOOST_TEST(std::abs(g.area - ax * ay) < 1e-14 * l1 * w1);
    BOOST_TEST(g.touching == (ax * ay > 0));
  }
}

BOOST_AUTO_TEST_CASE(square_vertex_into_face_area_is_depth_squared) {
  // A unit square turned 45 degrees, its lower vertex pushed a depth d into
  // the top face of a 5 x 1 rectangle: the overlap is a right isosceles
  // triangle of height d, area d^2; chord on the face, normal +y.
  const ConvexPolygon base = paper_rectangle(5.0);
  const ConvexPolygon sq = rectangle(1.0, 1.0);
  const double h = std::sqrt(0.5);  // centre-to-vertex distance
  for (double d : {1e-7, 1e-4, 1e-2, 0.1, 0.3}) {
    const Pose pb(0.3, 0.5 + h - d, M_PI / 4);
    const auto g = ov(base, Pose(0, 0, 0), sq, pb);
    BOOST_TEST(std::abs(g.area - d * d) < 1e-15 + 1e-12 * d * d);
    BOOST_TEST(std::abs(g.depth - d) < 1e-14);
    BOOST_TEST(std::abs(g.chord_length - 2 * d) < 1e-14);
    BOOST_TEST(g.crossings == 2);
    BOOST_TEST((g.normal - Vec2(0, 1)).norm() < 1e-14);
    BOOST_TEST((g.arm_i - Vec2(0.3, 0.5)).norm() < 1e-14);  // middle of the chord, on the face
    BOOST_TEST((g.arm_j - (g.arm_i - pb.position)).norm() < 1e-15);
    BOOST_TEST(g.normal_source == NormalSource::chord);
  }
}

BOOST_AUTO_TEST_CASE(symmetry_under_exchange) {
  const auto pool = polydem::testing::shape_pool(3);
  Rng rng(2);
  int touching = 0;
  double worst_miss = 0.0, worst_chord = 0.0, worst_scaled = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    const auto& a = pool[rng.integer(0, static_cast<int>(pool.size()) - 1)];
    const auto& b = pool[rng.integer(0, static_cast<int>(pool.size()) - 1)];
    const Pose pa(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-M_PI, M_PI));
    Pose pb = near_pose(rng, a, b);
    pb.position += pa.position;
    const auto ab = ov(a, pa, b, pb), ba = ov(b, pb, a, pa);
    BOOST_TEST(ab.touching == ba.touching);
    const double scale = std::max(a.area(), b.area());
    BOOST_TEST(std::abs(ab.area - ba.area) <= 1e-13 * scale);
    if (ab.touching) {
      ++touching;
      if (ab.normal_source == NormalSource::chord && ab.chord_length > 1e-6) {
        // The normal is antisymmetric to round-off, not exactly: the two
        // orders clip in different frames. Its error grows as the chord
        // shrinks (a direction from a short vector), so it is bounded per
        // unit of (size / chord); docs/MODEL.md quotes the worst.
        const double miss = (ab.normal + ba.normal).norm();
        const double size = std::sqrt(scale);
        BOOST_TEST(miss < 1e-9);
        BOOST_TEST(miss * ab.chord_length / size < 1e-13);
        if (miss > worst_miss) {
          worst_miss = miss;
          worst_chord = ab.chord_length;
        }
        worst_scaled = std::max(worst_scaled, miss * ab.chord_length / size);
      }
      BOOST_TEST(((ab.arm_i + pa.position) - (ba.arm_j + pa.position)).norm() < 1e-12);
      BOOST_TEST(std::abs(ab.depth - ba.depth) < 1e-9);
    }
  }
  BOOST_TEST(touching > 5000);
  BOOST_TEST_MESSAGE("worst |n_ij + n_ji| = " << worst_miss << " (chord " << worst_chord
                                                << " m); worst |n_ij + n_ji| chord / size = " << worst_scaled);
}

BOOST_AUTO_TEST_CASE(invariance_under_moving_the_pair) {
  const auto pool = polydem::testing::shape_pool(4);
  Rng rng(3);
  for (int trial = 0; trial < 5000; ++trial) {
    const auto& a = pool[rng.integer(0, static_cast<int>(pool.size()) - 1)];
    const auto& b = pool[rng.integer(0, static_cast<int>(pool.size()) - 1)];
    const Pose pb = near_pose(rng, a, b);
    const auto ref = ov(a, Pose(0, 0, 0), b, pb);
    // Rotation of the pair by phi about the origin.
    const double phi = rng.uniform(-M_PI, M_PI);
    const Rot r = Rot::from_angle(phi);
    // The rotated centre rounded to 2^-20 m so that adding the shift below
    // is exact: then the two poses differ by exactly the same vector.
    Vec2 q = r.apply(pb.position);
    q = Vec2(std::ldexp(std::round(std::ldexp(q.x(), 20)), -20),
             std::ldexp(std::round(std::ldexp(q.y(), 20)), -20));
    const auto rot = ov(a, Pose(0, 0, phi), b, Pose(q, pb.angle + phi));
    BOOST_TEST(std::abs(ref.area - rot.area) <= 1e-6 * std::max(a.area(), b.area()));
    // Shift by up to ~1e6 m (multiples of 1024 m): the result must not move.
    const Vec2 s(std::ldexp(std::round(rng.uniform(-1, 1) * 1024), 10),
                 std::ldexp(std::round(rng.uniform(-1, 1) * 1024), 10));
    const auto g = ov(a, Pose(s, phi), b, Pose(s + q, pb.angle + phi));
    BOOST_TEST(rot.touching == g.touching);
    BOOST_TEST(std::abs(rot.area - g.area) <= 1e-12 * std::max(a.area(), b.area()));
    if (rot.touching) BOOST_TEST((rot.normal - g.normal).norm() <= 1e-12);
    BOOST_TEST((rot.arm_i - g.arm_i).norm() <= 1e-12);
    // Rotation with an exact centre (no rounding): the geometry turns with it.
    const auto exact = ov(a, Pose(0, 0, phi), b, Pose(r.apply(pb.position), pb.angle + phi));
    BOOST_TEST(ref.touching == exact.touching);
    BOOST_TEST(std::abs(ref.area - exact.area) <= 1e-13 * std::max(a.area(), b.area()));
    if (ref.touching && ref.normal_source == NormalSource::chord && ref.chord_length > 1e-6) {
      BOOST_TEST((r.apply(ref.normal) - exact.normal).norm() < 1e-9);
      BOOST_TEST((r.apply(ref.arm_i) - exact.arm_i).norm() < 1e-9);
    }
  }
}

BOOST_AUTO_TEST_CASE(area_bounded_by_both_and_equal_when_inside) {
  const auto pool = polydem::testing::shape_pool(5);
  Rng rng(4);
  for (int trial = 0; trial < 5000; ++trial) {
    const auto& a = pool[rng.integer(0, static_cast<int>(pool.size()) - 1)];
    const auto& b = pool[rng.integer(0, static_cast<int>(pool.size()) - 1)];
    const auto g = ov(a, Pose(0, 0, 0.1), b, near_pose(rng, a, b));
    BOOST_TEST(finite(g));
    BOOST_TEST(g.area <= std::min(a.area(), b.area()) * (1 + 1e-14));
    BOOST_TEST(g.area >= 0.0);
  }
  // j strictly inside i: A = area_j, no crossing, contact point at j's centroid.
  const ConvexPolygon big = rectangle(5.0, 3.0), small = regular_polygon(6, 0.5);
  for (double ang : {0.0, 0.4, 2.0}) {
    const Pose pj(0.7, -0.3, ang);
    const auto g = ov(big, Pose(0, 0, 0), small, pj);
    BOOST_TEST(std::abs(g.area - small.area()) < 1e-14);
    BOOST_TEST(g.crossings == 0);
    BOOST_TEST((g.arm_i - pj.position).norm() < 1e-14);
    BOOST_TEST(g.normal_source == NormalSource::center_line);
    BOOST_TEST((g.normal - pj.position.normalized()).norm() < 1e-14);
  }
}

BOOST_AUTO_TEST_CASE(continuity_as_poses_vary) {
  // |dA| <= (sum of chord lengths) |ds| <= perimeter |ds| when b translates;
  // small rotations change A by O(dtheta). Sweep b through a.
  const ConvexPolygon a = paper_rectangle(3.0), b = regular_polygon(5, 0.9);
  const double step = 1e-4;
  double prev = ov(a, Pose(0, 0, 0), b, Pose(-3, 0.2, 0)).area;
  double worst = 0.0;
  for (int k = 1; k <= 60000; ++k) {
    const double x = -3 + k * step;
    const double ang = 0.3 * std::sin(x);
    const double cur = ov(a, Pose(0, 0, 0), b, Pose(x, 0.2 + 0.1 * x, ang)).area;
    worst = std::max(worst, std::abs(cur - prev) / step);
    prev = cur;
  }
  BOOST_TEST(worst < 2.0 * (2 * 3.0 + 2 * 1.0));  // well below the crude bound
}

BOOST_AUTO_TEST_CASE(normal_is_the_area_gradient) {
  // For a generic overlap, moving b by ds changes A by -L n . ds with
  // L = chord length (Reynolds transport); check by central differences.
  const auto pool = polydem::testing::shape_pool(6);
  Rng rng(5);
  int checked = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const auto& a = pool[rng.integer(0, static_cast<int>(pool.size()) - 1)];
    const auto& b = pool[rng.integer(0, static_cast<int>(pool.size()) - 1)];
    const Pose pb = near_pose(rng, a, b);
    const auto g = ov(a, Pose(0, 0, 0), b, pb);
    if (!g.touching || g.area < 1e-3 || g.crossings < 2) continue;
    const double h = 1e-6;
    Vec2 grad;
    for (int axis = 0; axis < 2; ++axis) {
      Pose p1 = pb, p2 = pb;
      p1.position[axis] += h;
      p2.position[axis] -= h;
      grad[axis] = (ov(a, Pose(0, 0, 0), b, p1).area - ov(a, Pose(0, 0, 0), b, p2).area) / (2 * h);
    }
    BOOST_TEST((grad + g.chord_length * g.normal).norm() < 1e-6 * (1 + g.chord_length));
    ++checked;
  }
  BOOST_TEST(checked > 500);
}

BOOST_AUTO_TEST_CASE(paper_face_to_face_case) {
  // Equal 5 x 1 rectangles stacked with depth d, vertices over vertices: the
  // chord joins the middles of the closest vertex pairs (paper section 2):
  // horizontal, at mid-depth, normal +y.
  const ConvexPolygon r = paper_rectangle(5.0);
  const double d = 0.01;
  PolygonOverlapDetail det = overlap_polygon_polygon_detail(r, Pose(0, 0, 0), r, Pose(0, 1 - d, 0));
  const auto& g = det.contact;
  BOOST_TEST(std::abs(g.area - 5 * d) < 1e-14);
  BOOST_TEST((g.normal - Vec2(0, 1)).norm() < 1e-15);
  BOOST_TEST(g.crossings == 2);
  BOOST_TEST(det.crossing_points.size() == 2u);
  for (const Vec2& p : det.crossing_points) {
    BOOST_TEST(std::abs(std::abs(p.x()) - 2.5) < 1e-15);
    BOOST_TEST(std::abs(p.y() - (0.5 - d / 2)) < 1e-15);
  }
  BOOST_TEST(std::abs(g.chord_length - 5.0) < 1e-14);
  BOOST_TEST(std::abs(g.depth - d) < 1e-15);
  // Same with the upper one rotated by pi (reversed vertex order): same answer.
  const auto h = ov(r, Pose(0, 0, 0), r, Pose(0, 1 - d, M_PI));
  BOOST_TEST(std::abs(h.area - 5 * d) < 1e-14);
  BOOST_TEST((h.normal - Vec2(0, 1)).norm() < 1e-15);
  BOOST_TEST(std::abs(h.arm_i.y() - (0.5 - d / 2)) < 1e-15);
}

BOOST_AUTO_TEST_CASE(face_to_face_offset_has_generic_chord) {
  // Upper rectangle shifted along x: two crossings on the lower's top face.
  const ConvexPolygon r = paper_rectangle(5.0);
  // The crossings are (-1.5, 0.5) (upper's left side on the lower's top) and
  // (2.5, 0.49) (lower's right side on the upper's bottom): the chord, and so
  // the normal, tilts by 0.01/4, which is also the direction of the area
  // gradient, A = (4 - dx) 0.01 - ... .
  const auto g = ov(r, Pose(0, 0, 0), r, Pose(1.0, 0.99, 0));
  BOOST_TEST(std::abs(g.area - 4.0 * 0.01) < 1e-14);
  BOOST_TEST((g.normal - Vec2(0.01, 4.0).normalized()).norm() < 1e-14);
  BOOST_TEST(std::abs(g.chord_length - std::hypot(4.0, 0.01)) < 1e-13);
  BOOST_TEST((g.arm_i - Vec2(0.5, 0.495)).norm() < 1e-14);
  // The faces are 0.01 m apart: the depth is that gap measured along the
  // normal, 0.01 / cos(0.0025 rad), although the overlap's extent along the
  // tilted normal is about 0.02 m.
  BOOST_TEST(std::abs(g.depth - 0.01 / std::cos(std::atan(0.0025))) < 1e-12);
}

BOOST_AUTO_TEST_CASE(depth_is_the_largest_cross_section) {
  // Brute force: lines parallel to the normal swept across the intersection
  // polygon; the longest section must equal the reported depth.
  const auto pool = polydem::testing::shape_pool(8);
  Rng rng(6);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto& a = pool[rng.integer(0, static_cast<int>(pool.size()) - 1)];
    const auto& b = pool[rng.integer(0, static_cast<int>(pool.size()) - 1)];
    const auto d = overlap_polygon_polygon_detail(a, Pose(0, 0, 0), b, near_pose(rng, a, b));
    if (!d.contact.touching || d.contact.area < 1e-6) continue;
    const Vec2 n = d.contact.normal, t = perp_ccw(n);
    const auto& poly = d.intersection;
    double smin = INFINITY, smax = -INFINITY;
    for (const Vec2& p : poly) {
      smin = std::min(smin, t.dot(p));
      smax = std::max(smax, t.dot(p));
    }
    double best = 0.0;
    for (int i = 0; i <= 4000; ++i) {
      const double sv = smin + (smax - smin) * i / 4000.0;
      double lo = INFINITY, hi = -INFINITY;
      for (std::size_t k = 0; k < poly.size(); ++k) {
        const Vec2& p = poly[k];
        const Vec2& q = poly[(k + 1) % poly.size()];
        const double sp = t.dot(p) - sv, sq = t.dot(q) - sv;
        if ((sp <= 0 && sq >= 0) || (sp >= 0 && sq <= 0)) {
          const double u = sp == sq ? 0.0 : sp / (sp - sq);
          const double h = n.dot(p + u * (q - p));
          lo = std::min(lo, h);
          hi = std::max(hi, h);
        }
      }
      if (hi > lo) best = std::max(best, hi - lo);
    }
    // The sweep misses the maximum by at most the slope times half a step.
    BOOST_TEST(best <= d.contact.depth + 1e-12);
    BOOST_TEST(best >= d.contact.depth - 2e-3 * (smax - smin));
    BOOST_TEST(d.contact.depth * (smax - smin) >= d.contact.area * (1 - 1e-12));  // max >= mean
    ++checked;
  }
  BOOST_TEST(checked > 100);
}

BOOST_AUTO_TEST_CASE(cross_shaped_overlap) {
  // Two 5 x 1 rectangles crossed at right angles: four crossings. Centred,
  // the chord sums to zero (no preferred normal): fallback to body i's x axis.
  const ConvexPolygon r = paper_rectangle(5.0);
  const auto c0 = ov(r, Pose(0, 0, 0), r, Pose(0, 0, M_PI / 2));
  BOOST_TEST(std::abs(c0.area - 1.0) < 1e-14);
  BOOST_TEST(c0.crossings == 4);
  BOOST_TEST(c0.normal_source == NormalSource::body_axis);
  BOOST_TEST(finite(c0));
  // Off centre along y: still zero chord, so the centre line is used.
  const auto c1 = ov(r, Pose(0, 0, 0), r, Pose(0.0, 0.2, M_PI / 2));
  BOOST_TEST(c1.normal_source == NormalSource::center_line);
  BOOST_TEST((c1.normal - Vec2(0, 1)).norm() < 1e-14);
  // Tilted cross: a chord exists, the normal is the area gradient (checked
  // generally above); it must be finite and unit.
  const auto c2 = ov(r, Pose(0, 0, 0), r, Pose(0.3, 0.1, 1.2));
  BOOST_TEST(c2.crossings == 4);
  BOOST_TEST(std::abs(c2.normal.norm() - 1) < 1e-14);
}

BOOST_AUTO_TEST_CASE(vertex_exactly_on_edge) {
  // The square's vertex exactly on the rectangle's face: zero area, not
  // touching; an epsilon deeper: area eps^2, chord on the face.
  const ConvexPolygon base = paper_rectangle(5.0), sq = rectangle(1.0, 1.0);
  const double h = std::sqrt(0.5);
  const auto g0 = ov(base, Pose(0, 0, 0), sq, Pose(0, 0.5 + h, M_PI / 4));
  BOOST_TEST(g0.area < 1e-30);
  // A triangle's vertex exactly on the base's top face, the rest of it
  // reaching below: area 0.15 (integral of 0.3 x over [0, 1]), chord along the
  // face from the vertex to where the opposite edge crosses it.
  const std::vector<Vec2> tri{{0, 0.5}, {1, 0.2}, {1, 1}};
  const ConvexPolygon t(tri);
  const auto g1 = ov(base, Pose(0, 0, 0), t, Pose(t.input_centroid(), 0));
  BOOST_TEST(std::abs(g1.area - 0.15) < 1e-14);
  BOOST_TEST(finite(g1));
  BOOST_TEST(g1.crossings == 2);
  BOOST_TEST((g1.normal - Vec2(0, 1)).norm() < 1e-14);
  BOOST_TEST((g1.arm_i - Vec2(0.5, 0.5)).norm() < 1e-14);
  // An axis-aligned square whose right edge lies on the base's right edge:
  // the shared edge counts half, tilting the normal by atan(0.05) (the mean of
  // the two one-sided area gradients).
  const auto g2 = ov(base, Pose(0, 0, 0), sq, Pose(2.0, 0.9, 0));
  BOOST_TEST(std::abs(g2.area - 0.1) < 1e-15);
  BOOST_TEST((g2.normal - Vec2(0.05, 1.0).normalized()).norm() < 1e-14);
}

BOOST_AUTO_TEST_CASE(collinear_overlapping_edges) {
  // Same bottom line: the square lies inside the base with its bottom edge on
  // the base's bottom edge. The shared edge counts half to each boundary, so
  // the normal points down (out through the shared face) for (base, square)
  // and up for (square, base): exactly opposite.
  const ConvexPolygon base = paper_rectangle(5.0), sq = rectangle(0.6, 0.6);
  const auto g = ov(base, Pose(0, 0, 0), sq, Pose(0.5, -0.2, 0));
  BOOST_TEST(std::abs(g.area - 0.36) < 1e-15);
  BOOST_TEST(g.normal_source == NormalSource::chord);
  BOOST_TEST((g.normal - Vec2(0, -1)).norm() < 1e-15);
  const auto r = ov(sq, Pose(0.5, -0.2, 0), base, Pose(0, 0, 0));
  BOOST_TEST((g.normal + r.normal).norm() < 1e-15);
  // Side by side with collinear top and bottom edges, overlapping by 0.2 in x.
  const auto s = ov(base, Pose(0, 0, 0), base, Pose(4.8, 0, 0));
  BOOST_TEST(std::abs(s.area - 0.2) < 1e-14);
  BOOST_TEST((s.normal - Vec2(1, 0)).norm() < 1e-15);
  BOOST_TEST(std::abs(s.arm_i.y()) < 1e-15);
  BOOST_TEST(std::abs(s.arm_i.x() - 2.4) < 1e-14);  // chord at mid-overlap
}

BOOST_AUTO_TEST_CASE(identical_poses) {
  const ConvexPolygon r = paper_rectangle(2.0);
  const auto g = ov(r, Pose(1, 1, 0.3), r, Pose(1, 1, 0.3));
  BOOST_TEST(std::abs(g.area - 2.0) < 1e-14);
  BOOST_TEST(g.normal_source == NormalSource::body_axis);
  BOOST_TEST((g.normal - Vec2(std::cos(0.3), std::sin(0.3))).norm() < 1e-15);
  BOOST_TEST(g.arm_i.norm() < 1e-14);
  BOOST_TEST(finite(g));
}

BOOST_AUTO_TEST_CASE(tiny_overlaps) {
  // Overlaps down to 1e-14 of a particle's area, face on and vertex on.
  const ConvexPolygon r = paper_rectangle(5.0);
  for (double frac : {1e-6, 1e-10, 1e-12, 1e-14}) {
    const double area = frac * r.area();
    // Face on: a 5 x depth sliver, depth = area / 4 for a 1 m shift.
    const double depth = area / 4.0;
    const auto g = ov(r, Pose(0, 0, 0), r, Pose(1.0, 1.0 - depth, 0));
    BOOST_TEST(std::abs(g.area - area) < 1e-12 * r.area() * 1e-2 + 1e-10 * area);
    // Vertex on (45 degrees): depth^2 = area.
    const ConvexPolygon sq = rectangle(1.0, 1.0);
    const double d = std::sqrt(area);
    const auto v = ov(r, Pose(0, 0, 0), sq, Pose(0.2, 0.5 + std::sqrt(0.5) - d, M_PI / 4));
    BOOST_TEST(std::abs(v.area - area) < 1e-16 + 1e-6 * area);
    BOOST_TEST((v.normal - Vec2(0, 1)).norm() < 1e-6);
  }
}

BOOST_AUTO_TEST_CASE(far_from_origin) {
  // The result depends only on the relative pose.
  const ConvexPolygon a = paper_rectangle(4.0), b = regular_polygon(6, 0.7);
  // Relative centre with few bits, so that o + q is exact for |o| <= 1e8.
  const Vec2 q(1.9375, 0.8125);
  const auto ref = ov(a, Pose(0, 0, 0.2), b, Pose(q, 0.57));
  BOOST_TEST(ref.touching);
  for (double far : {1e3, 1e6, 1e8}) {
    const Vec2 o(far, -far);
    const auto g = ov(a, Pose(o, 0.2), b, Pose(o + q, 0.57));
    BOOST_TEST(std::abs(g.area - ref.area) < 1e-12 * a.area());
    BOOST_TEST((g.normal - ref.normal).norm() < 1e-12);
    BOOST_TEST((g.arm_i - ref.arm_i).norm() < 1e-12);
  }
}

BOOST_AUTO_TEST_CASE(separating_axis_gap_matches_known_distances) {
  const ConvexPolygon r = paper_rectangle(2.0);
  BOOST_TEST(std::abs(separating_axis_gap(r, Pose(0, 0, 0), r, Pose(0, 1.25, 0)) - 0.25) < 1e-15);
  BOOST_TEST(std::abs(separating_axis_gap(r, Pose(0, 0, 0), r, Pose(0, 0.75, 0)) + 0.25) < 1e-15);
  BOOST_TEST(!ov(r, Pose(0, 0, 0), r, Pose(0, 1.25, 0)).touching);
  BOOST_TEST(!ov(r, Pose(0, 0, 0), r, Pose(0, 1.0, 0)).touching);  // touching faces: zero area
}

// Point-symmetric polygons are projected on half their axes (the other half
// negated). Against the same rectangles with the symmetry broken by one ulp
// in one vertex (projected on every axis): the same gaps, the same contact,
// to round-off, over random near pairs of a rod and a square, both ways.
BOOST_AUTO_TEST_CASE(symmetric_polygons_give_the_plain_separating_axis_test) {
  const ConvexPolygon rod = paper_rectangle(5.0), square = paper_rectangle(1.0);
  auto broken = [](const ConvexPolygon& p) {
    std::vector<Vec2> v(p.vertices().begin(), p.vertices().end());
    v[0].x() = std::nextafter(v[0].x(), -1e300);
    return ConvexPolygon(v);
  };
  const ConvexPolygon rod_b = broken(rod), square_b = broken(square);
  BOOST_TEST(rod.symmetric());
  BOOST_TEST(square.symmetric());
  BOOST_TEST(!rod_b.symmetric());
  BOOST_TEST(!square_b.symmetric());
  Rng rng(7);
  int touching = 0, apart = 0;
  for (int k = 0; k < 4000; ++k) {
    const ConvexPolygon& a = k % 2 ? rod : square;
    const ConvexPolygon& b = k % 4 < 2 ? rod : square;
    const ConvexPolygon& ab = k % 2 ? rod_b : square_b;
    const ConvexPolygon& bb = k % 4 < 2 ? rod_b : square_b;
    const Pose pa(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-M_PI, M_PI));
    const Pose pb = near_pose(rng, a, b);
    const double g = separating_axis_gap(a, pa, b, pb), gb = separating_axis_gap(ab, pa, bb, pb);
    BOOST_TEST(std::abs(g - gb) < 1e-13, "gap " << g << " against " << gb << " at pair " << k);
    const ContactGeometry c = ov(a, pa, b, pb), cb = ov(ab, pa, bb, pb);
    if (c.touching != cb.touching) continue;  // a contact of zero width one way (allowed by round-off)
    (c.touching ? touching : apart) += 1;
    if (c.touching) {
      BOOST_TEST(std::abs(c.area - cb.area) <= 1e-12 * std::max(1.0, c.area));
      BOOST_TEST((c.normal - cb.normal).norm() < 1e-6);
    }
  }
  BOOST_TEST(touching > 400);
  BOOST_TEST(apart > 400);
}

BOOST_AUTO_TEST_SUITE_END()
