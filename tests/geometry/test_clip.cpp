// Clipping: the intersection of two convex polygons by half-planes, with the
// owner of every edge. Checked against closed forms (rectangles, a triangle
// cut by a line), against symmetry (A with B equals B with A), and for every
// vertex of the result lying in both polygons.
#include "polydem/geometry/clip.hpp"
#include "polydem/geometry/polygon.hpp"
#include "polydem/geometry/shapes.hpp"
#include "support/random_pairs.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <vector>

using namespace polydem;

namespace {

// The half-planes {p : n . p <= c} of a counter-clockwise polygon.
struct HalfPlanes {
  std::vector<Vec2> normals;
  std::vector<double> offsets;
};

HalfPlanes half_planes(const std::vector<Vec2>& v) {
  HalfPlanes h;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Vec2 e = v[(k + 1) % v.size()] - v[k];
    const Vec2 n = Vec2(e.y(), -e.x()).normalized();  // outward for a counter-clockwise loop
    h.normals.push_back(n);
    h.offsets.push_back(n.dot(v[k]));
  }
  return h;
}

ClipPolygon intersect(const std::vector<Vec2>& first, const std::vector<Vec2>& second) {
  const HalfPlanes h = half_planes(first);
  std::vector<double> x, y;
  for (const Vec2& p : second) {
    x.push_back(p.x());
    y.push_back(p.y());
  }
  ClipPolygon out;
  clip_convex(h.normals, h.offsets, x.data(), y.data(), static_cast<int>(second.size()), 1e-12, out);
  return out;
}

double area(const ClipPolygon& c) {
  if (c.count < 3) return 0.0;
  return signed_area(std::span<const Vec2>(c.v.data(), static_cast<std::size_t>(c.count)));
}

std::vector<Vec2> box(double x0, double y0, double x1, double y1) {
  return {Vec2(x0, y0), Vec2(x1, y0), Vec2(x1, y1), Vec2(x0, y1)};
}

// The vertices of a polygon at a pose.
std::vector<Vec2> placed(const ConvexPolygon& p, const Pose& pose) {
  const Transform t(pose);
  std::vector<Vec2> v;
  for (int k = 0; k < p.size(); ++k) v.push_back(t.position + t.rotation.apply(p.vertex(k)));
  return v;
}

bool inside(const std::vector<Vec2>& poly, const Vec2& q, double tol) {
  const HalfPlanes h = half_planes(poly);
  for (std::size_t k = 0; k < h.normals.size(); ++k)
    if (h.normals[k].dot(q) > h.offsets[k] + tol) return false;
  return true;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(geometry_clip)

BOOST_AUTO_TEST_CASE(two_rectangles_overlap_in_their_common_rectangle_with_owners) {
  // [0, 2] x [0, 1] and [1.5, 4] x [0.25, 0.75]: the overlap is [1.5, 2] x [0.25, 0.75].
  const ClipPolygon c = intersect(box(0, 0, 2, 1), box(1.5, 0.25, 4, 0.75));
  BOOST_TEST(c.count == 4);
  BOOST_TEST(area(c) == 0.25, boost::test_tools::tolerance(1e-14));
  int first = 0, second = 0;
  for (int k = 0; k < c.count; ++k) {
    first += c.owner[static_cast<std::size_t>(k)] == EdgeOwner::first;
    second += c.owner[static_cast<std::size_t>(k)] == EdgeOwner::second;
  }
  // One edge (x = 2) lies on the first rectangle, three on the second.
  BOOST_TEST(first == 1);
  BOOST_TEST(second == 3);
}

BOOST_AUTO_TEST_CASE(a_half_plane_cuts_a_triangle_as_the_closed_form_says) {
  // The triangle (0,0), (2,0), (0,2) cut by x <= t keeps 2t - t^2/2 of area.
  ClipPolygon tri;
  tri.count = 3;
  tri.v[0] = Vec2(0, 0);
  tri.v[1] = Vec2(2, 0);
  tri.v[2] = Vec2(0, 2);
  tri.owner.fill(EdgeOwner::second);
  for (double t : {0.1, 0.5, 1.0, 1.7, 1.99}) {
    ClipPolygon out;
    clip_by_half_plane(tri, Vec2(1, 0), t, 1e-12, out);
    BOOST_TEST(area(out) == 2.0 * t - 0.5 * t * t, boost::test_tools::tolerance(1e-13));
    for (int k = 0; k < out.count; ++k) BOOST_TEST(out.v[static_cast<std::size_t>(k)].x() <= t + 1e-12);
  }
  ClipPolygon none;
  clip_by_half_plane(tri, Vec2(1, 0), -0.5, 1e-12, none);  // the whole triangle is beyond the line
  BOOST_TEST(none.count < 3);
}

BOOST_AUTO_TEST_CASE(random_pairs_give_the_same_area_either_way_round_inside_both) {
  polydem::testing::Rng rng(17);
  const ConvexPolygon shapes[] = {paper_rectangle(1.0), paper_rectangle(3.0), regular_polygon(6, 0.8),
                                  regular_polygon(5, 1.1)};
  int overlapping = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const ConvexPolygon& a = shapes[trial % 4];
    const ConvexPolygon& b = shapes[(trial / 4) % 4];
    const std::vector<Vec2> pa = placed(a, Pose(0, 0, rng.uniform(-M_PI, M_PI)));
    const std::vector<Vec2> pb = placed(b, Pose(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-M_PI, M_PI)));
    const ClipPolygon ab = intersect(pa, pb), ba = intersect(pb, pa);
    const double s = area(ab), t = area(ba);
    BOOST_TEST(std::abs(s - t) <= 1e-12 * std::max(1.0, s));
    BOOST_TEST(s >= 0.0);
    BOOST_TEST(s <= std::min(a.area(), b.area()) * (1.0 + 1e-12));
    for (int k = 0; k < ab.count; ++k) {
      const Vec2& q = ab.v[static_cast<std::size_t>(k)];
      BOOST_TEST((inside(pa, q, 1e-9) && inside(pb, q, 1e-9)));
    }
    overlapping += s > 0.0;
  }
  BOOST_TEST(overlapping > 500);  // the trials do overlap, often
}

// Two regular 32-gons about one centre, one turned by half a step: their
// intersection is the regular 64-gon with their apothem, the most vertices
// a clip can give (ClipPolygon::kCapacity), every vertex a crossing and the
// owners alternating. Area of a regular 2n-gon of apothem r: 2n r^2 tan(pi/2n).
BOOST_AUTO_TEST_CASE(the_largest_intersection_fills_the_capacity_exactly) {
  constexpr int n = ConvexPolygon::kMaxVertices;
  const double R = 0.8, r = R * std::cos(M_PI / n);
  const ConvexPolygon p = regular_polygon(n, R);
  const std::vector<Vec2> a = placed(p, Pose(0.3, -0.2, 0.0)), b = placed(p, Pose(0.3, -0.2, M_PI / n));
  const ClipPolygon c = intersect(a, b);
  BOOST_TEST(c.count == ClipPolygon::kCapacity);
  const double want = 2.0 * n * r * r * std::tan(M_PI / (2.0 * n));
  BOOST_TEST(std::abs(area(c) - want) <= 1e-12 * want, "area " << area(c) << " against " << want);
  int first = 0, second = 0;
  for (int k = 0; k < c.count; ++k) {
    first += c.owner[static_cast<std::size_t>(k)] == EdgeOwner::first;
    second += c.owner[static_cast<std::size_t>(k)] == EdgeOwner::second;
    BOOST_TEST((c.owner[static_cast<std::size_t>(k)] != c.owner[static_cast<std::size_t>((k + 1) % c.count)]));
  }
  BOOST_TEST(first == n);
  BOOST_TEST(second == n);
}

// Vertices on the clip line (within snap) stay as they are and make no new
// vertex; an edge along the line belongs to both polygons.
BOOST_AUTO_TEST_CASE(vertices_on_the_line_are_kept_and_edges_along_it_are_shared) {
  ClipPolygon sq;
  sq.count = 4;
  sq.v[0] = Vec2(0, 0);
  sq.v[1] = Vec2(1, 0);
  sq.v[2] = Vec2(1, 1);
  sq.v[3] = Vec2(0, 1);
  sq.owner.fill(EdgeOwner::second);
  ClipPolygon out;
  clip_by_half_plane(sq, Vec2(1, 0), 1.0, 1e-12, out);  // x <= 1: the right edge on the line
  BOOST_TEST(out.count == 4);
  for (int k = 0; k < 4; ++k) BOOST_TEST((out.v[static_cast<std::size_t>(k)] == sq.v[static_cast<std::size_t>(k)]));
  BOOST_TEST((out.owner[1] == EdgeOwner::both));
  BOOST_TEST((out.owner[0] == EdgeOwner::second));
  clip_by_half_plane(sq, Vec2(1, 1) / std::sqrt(2.0), 1.0 / std::sqrt(2.0), 1e-12, out);  // x + y <= 1
  BOOST_TEST(out.count == 3);  // vertices 1 and 3 on the line, 2 cut off, no new vertex
  BOOST_TEST((out.v[0] == sq.v[0]));
  BOOST_TEST((out.v[1] == sq.v[1]));
  BOOST_TEST((out.v[2] == sq.v[3]));
  BOOST_TEST((out.owner[1] == EdgeOwner::first));  // vertex 1 -> 3 runs along the line
}

BOOST_AUTO_TEST_SUITE_END()
