// Shape factories and the Shape wrapper's per-kind properties.
#include "polydem/core/error.hpp"
#include "polydem/geometry/disc.hpp"
#include "polydem/geometry/shapes.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>

using namespace polydem;

BOOST_AUTO_TEST_SUITE(geometry_shapes)

BOOST_AUTO_TEST_CASE(paper_rectangle_is_d_by_1_along_x) {
  for (double d : {1.0, 2.0, 5.0}) {
    const ConvexPolygon r = paper_rectangle(d);
    BOOST_TEST(r.size() == 4);
    BOOST_TEST(std::abs(r.area() - d) < 1e-15 * d);
    double xmax = 0, ymax = 0;
    for (const Vec2& v : r.vertices()) {
      xmax = std::max(xmax, std::abs(v.x()));
      ymax = std::max(ymax, std::abs(v.y()));
    }
    BOOST_TEST(xmax == 0.5 * d);
    BOOST_TEST(ymax == 0.5);
  }
}

BOOST_AUTO_TEST_CASE(factories_reject_bad_parameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  BOOST_CHECK_THROW(paper_rectangle(0.5), InvalidArgument);
  BOOST_CHECK_THROW(paper_rectangle(nan), InvalidArgument);
  BOOST_CHECK_THROW(rectangle(0.0, 1.0), InvalidArgument);
  BOOST_CHECK_THROW(rectangle(1.0, -1.0), InvalidArgument);
  BOOST_CHECK_THROW(regular_polygon(2, 1.0), InvalidArgument);
  BOOST_CHECK_THROW(regular_polygon(33, 1.0), InvalidArgument);
  BOOST_CHECK_THROW(regular_polygon(5, 0.0), InvalidArgument);
  BOOST_CHECK_THROW(Disc{0.0}, InvalidArgument);
  BOOST_CHECK_THROW(Disc{nan}, InvalidArgument);
  BOOST_CHECK_THROW(Disc(std::numeric_limits<double>::infinity()), InvalidArgument);
  // Its inertia, r^4, would overflow or round to zero.
  BOOST_CHECK_THROW(Disc{1e300}, InvalidArgument);
  BOOST_CHECK_THROW(Disc{1e-300}, InvalidArgument);
  BOOST_TEST(std::isfinite(Disc{1e50}.moment_of_inertia(1.0)));
  BOOST_TEST(Disc{1e-50}.moment_of_inertia(1.0) > 0.0);
  try {
    paper_rectangle(0.5);
  } catch (const InvalidArgument& e) {
    BOOST_TEST(std::string(e.what()).find(">= 1") != std::string::npos);
  }
}

BOOST_AUTO_TEST_CASE(disc_closed_forms) {
  const Disc d(0.5);
  BOOST_TEST(std::abs(d.area() - M_PI * 0.25) < 1e-15);
  BOOST_TEST(std::abs(d.second_moment() - M_PI * std::pow(0.5, 4) / 2) < 1e-15);
  BOOST_TEST(std::abs(d.moment_of_inertia(3.0) - 3.0 * M_PI * std::pow(0.5, 4) / 2) < 1e-15);
  BOOST_TEST(d.bounding_radius() == 0.5);
}

BOOST_AUTO_TEST_CASE(regular_polygon_tends_to_disc) {
  // Area and inertia of an inscribed n-gon approach the disc's from below.
  const Disc disc(1.0);
  double prev_area = 0.0;
  for (int n = 3; n <= 32; ++n) {
    const ConvexPolygon p = regular_polygon(n, 1.0);
    BOOST_TEST(p.area() < disc.area());
    BOOST_TEST(p.area() > prev_area);
    prev_area = p.area();
  }
  const ConvexPolygon p32 = regular_polygon(32, 1.0);
  BOOST_TEST(std::abs(p32.area() / disc.area() - 1.0) < 7e-3);
  BOOST_TEST(std::abs(p32.second_moment() / disc.second_moment() - 1.0) < 1.3e-2);
}

BOOST_AUTO_TEST_SUITE_END()
