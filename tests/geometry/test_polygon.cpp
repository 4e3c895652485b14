// ConvexPolygon: validation of input, and area, centroid, second moment,
// bounding radius and principal axis against closed forms.
#include "polydem/core/error.hpp"
#include "polydem/geometry/polygon.hpp"
#include "polydem/geometry/shapes.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace polydem;

namespace {

std::string error_of(const std::vector<Vec2>& v) {
  try {
    ConvexPolygon p(v);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(geometry_polygon)

BOOST_AUTO_TEST_CASE(rectangle_area_inertia_radius_axis) {
  for (double l : {1.0, 2.5, 5.0}) {
    for (double w : {0.5, 1.0}) {
      const ConvexPolygon r = rectangle(l, w);
      BOOST_TEST(std::abs(r.area() - l * w) < 1e-14 * l * w);
      // J = A (l^2 + w^2) / 12 for a rectangle about its centre.
      const double j = l * w * (l * l + w * w) / 12.0;
      BOOST_TEST(std::abs(r.second_moment() - j) < 1e-14 * j);
      BOOST_TEST(std::abs(r.moment_of_inertia(2.5) - 2.5 * j) < 1e-14 * j);
      BOOST_TEST(std::abs(r.bounding_radius() - 0.5 * std::hypot(l, w)) < 1e-15);
      if (l > w) BOOST_TEST(std::abs(r.principal_axis_angle()) < 1e-15);
      if (l < w) BOOST_TEST(std::abs(r.principal_axis_angle() - M_PI / 2) < 1e-15);
    }
  }
}

BOOST_AUTO_TEST_CASE(regular_polygon_closed_forms) {
  for (int n = 3; n <= 32; ++n) {
    const double r = 0.7, a = 2.0 * M_PI / n;
    const ConvexPolygon p = regular_polygon(n, r);
    const double area = 0.5 * n * r * r * std::sin(a);
    const double j = n * std::pow(r, 4) * std::sin(a) * (2.0 + std::cos(a)) / 12.0;
    BOOST_TEST(std::abs(p.area() - area) < 1e-14);
    BOOST_TEST(std::abs(p.second_moment() - j) < 1e-14);
    BOOST_TEST(std::abs(p.bounding_radius() - r) < 1e-14);
    BOOST_TEST(p.principal_axis_angle() == 0.0);  // isotropic: defined as 0
  }
}

BOOST_AUTO_TEST_CASE(triangle_centroid_and_inertia) {
  // Right triangle with legs 3 and 6 at an offset: centroid at the mean of the
  // vertices; J about the centroid = A (a^2 + b^2) / 18 for legs a, b.
  const Vec2 off(10.0, -4.0);
  const std::vector<Vec2> v{off, off + Vec2(3, 0), off + Vec2(0, 6)};
  const ConvexPolygon t(v);
  BOOST_TEST((t.input_centroid() - (off + Vec2(1, 2))).norm() < 1e-14);
  BOOST_TEST(std::abs(t.area() - 9.0) < 1e-14);
  BOOST_TEST(std::abs(t.second_moment() - 9.0 * (9.0 + 36.0) / 18.0) < 1e-12);
  Vec2 mean = Vec2::Zero();
  for (const Vec2& p : t.vertices()) mean += p;
  BOOST_TEST(mean.norm() < 1e-14);  // body frame origin at the centroid
}

BOOST_AUTO_TEST_CASE(principal_axis_follows_rotation) {
  const ConvexPolygon r = rectangle(4.0, 1.0);
  for (double ang : {0.3, -1.2, 1.5}) {
    const std::vector<Vec2> v = world_vertices(r, Pose(Vec2(1.0, 2.0), ang));
    const ConvexPolygon q(v);
    double expected = ang;
    if (expected <= -M_PI / 2) expected += M_PI;
    BOOST_TEST(std::abs(q.principal_axis_angle() - expected) < 1e-12);
    BOOST_TEST(std::abs(q.area() - 4.0) < 1e-13);
    BOOST_TEST((q.input_centroid() - Vec2(1.0, 2.0)).norm() < 1e-14);
  }
}

BOOST_AUTO_TEST_CASE(normals_are_outward_and_offsets_match) {
  const ConvexPolygon p = regular_polygon(7, 1.3);
  for (int k = 0; k < p.size(); ++k) {
    const Vec2 n = p.normals()[k];
    BOOST_TEST(std::abs(n.norm() - 1.0) < 1e-15);
    BOOST_TEST(std::abs(n.dot(p.vertex((k + 1) % p.size())) - p.offsets()[k]) < 1e-15);
    BOOST_TEST(p.offsets()[k] > 0.0);  // origin (centroid) strictly inside
  }
}

BOOST_AUTO_TEST_CASE(bad_input_is_rejected_with_a_reason) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  BOOST_TEST(contains(error_of({{0, 0}, {1, 0}}), "3 to 32 vertices"));
  BOOST_TEST(contains(error_of({{0, 0}, {0, 1}, {1, 0}}), "clockwise"));
  BOOST_TEST(contains(error_of({{0, 0}, {2, 0}, {1, 0.2}, {2, 2}, {0, 2}}), "reflex"));
  BOOST_TEST(contains(error_of({{0, 0}, {1, 0}, {1, 0}, {0, 1}}), "coincide"));
  BOOST_TEST(contains(error_of({{0, 0}, {1, 0}, {2, 0}, {0, 1}}), "collinear"));
  BOOST_TEST(contains(error_of({{0, 0}, {1, nan}, {0, 1}}), "NaN or infinite"));
  BOOST_TEST(contains(error_of({{0, 0}, {inf, 0}, {0, 1}}), "NaN or infinite"));
  BOOST_TEST(contains(error_of({{1, 1}, {1, 1}, {1, 1}}), "coincide"));
  // A huge triangle is refused for its size, not as coinciding vertices
  // (its lengths' squares overflowed to inf and made every edge "short").
  const std::string huge = error_of({{0, 0}, {1e200, 0}, {0, 1e200}});
  BOOST_TEST(contains(huge, "too far out"));
  BOOST_TEST(!contains(huge, "coincide"));
  // All on one line: no area (it was called "clockwise"); a tiny polygon
  // whose area would underflow; an edge too short to resolve (it was
  // "coincide", though the vertices differ).
  const std::string line = error_of({{0, 0}, {1, 0}, {2, 0}});
  BOOST_TEST(contains(line, "lie on one line"));
  BOOST_TEST(!contains(line, "clockwise"));
  BOOST_TEST(contains(error_of({{0, 0}, {1e-300, 0}, {0, 1e-300}}), "it must be at least 1e-50 m"));
  const std::string thin = error_of({{0, 0}, {1e-300, 0}, {1e-300, 1}, {0, 1}});
  BOOST_TEST(contains(thin, "are 1e-300 m apart, less than 1e-12 of the polygon's size"));
  BOOST_TEST(!contains(thin, "coincide"));
  BOOST_CHECK_NO_THROW(ConvexPolygon(std::vector<Vec2>{{0, 0}, {1e-50, 0}, {0, 1e-50}}));
  BOOST_CHECK_NO_THROW(ConvexPolygon(std::vector<Vec2>{{0, 0}, {1e50, 0}, {0, 1e50}}).moment_of_inertia(1.0));
  BOOST_TEST(std::isfinite(ConvexPolygon(std::vector<Vec2>{{0, 0}, {1e50, 0}, {0, 1e50}}).moment_of_inertia(1.0)));
  // A pentagram's vertex order turns left at every corner but winds twice.
  std::vector<Vec2> star;
  for (int k = 0; k < 5; ++k) star.emplace_back(std::cos(4 * M_PI * k / 5), std::sin(4 * M_PI * k / 5));
  BOOST_TEST(contains(error_of(star), "winds"));
  std::vector<Vec2> many(33);
  for (int k = 0; k < 33; ++k) many[k] = Vec2(std::cos(2 * M_PI * k / 33), std::sin(2 * M_PI * k / 33));
  BOOST_TEST(contains(error_of(many), "got 33"));
  BOOST_CHECK_THROW(rectangle(4.0, 1.0).moment_of_inertia(-1.0), InvalidArgument);
  BOOST_CHECK_THROW(rectangle(4.0, 1.0).moment_of_inertia(nan), InvalidArgument);
}

BOOST_AUTO_TEST_CASE(signed_area_of_loops) {
  const std::vector<Vec2> ccw{{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  const std::vector<Vec2> cw{{0, 0}, {0, 1}, {2, 1}, {2, 0}};
  BOOST_TEST(signed_area(ccw) == 2.0);
  BOOST_TEST(signed_area(cw) == -2.0);
  // About the first vertex: no loss far from the origin.
  std::vector<Vec2> far = ccw;
  for (Vec2& p : far) p += Vec2(1e6, -1e6);
  BOOST_TEST(signed_area(far) == 2.0);
}

// symmetric(): exactly point-symmetric as stored, and nothing else.
BOOST_AUTO_TEST_CASE(point_symmetry_is_recognised_exactly) {
  BOOST_TEST(paper_rectangle(5.0).symmetric());
  BOOST_TEST(paper_rectangle(1.0).symmetric());
  BOOST_TEST(!ConvexPolygon(std::vector<Vec2>{{0, 0}, {1, 0}, {0, 1}}).symmetric());  // odd count
  BOOST_TEST(!ConvexPolygon(std::vector<Vec2>{{0, 0}, {2, 0}, {1.5, 1}, {0.5, 1}}).symmetric());  // trapezium
  for (const ConvexPolygon& p : {paper_rectangle(3.0), ConvexPolygon(std::vector<Vec2>{{0, 0}, {2, 0}, {3, 1}, {1, 1}})}) {
    if (!p.symmetric()) continue;
    const int n = p.size();
    for (int k = 0; k < n / 2; ++k) {
      BOOST_TEST(p.vertex(k + n / 2).x() == -p.vertex(k).x());
      BOOST_TEST(p.normals()[static_cast<std::size_t>(k + n / 2)].y() == -p.normals()[static_cast<std::size_t>(k)].y());
    }
  }
}

BOOST_AUTO_TEST_SUITE_END()
