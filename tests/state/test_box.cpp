// Box: minimum image, wrapping with image counts, and the size refusal.
#include "polydem/core/error.hpp"
#include "polydem/state/box.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>

using namespace polydem;

BOOST_AUTO_TEST_SUITE(state_box)

BOOST_AUTO_TEST_CASE(minimum_image_is_the_nearest) {
  const Box b = Box::periodic(10.0, 4.0);
  BOOST_TEST((b.minimum_image(Vec2(9.0, 0.0)) - Vec2(-1.0, 0.0)).norm() < 1e-15);
  BOOST_TEST((b.minimum_image(Vec2(-9.0, 3.5)) - Vec2(1.0, -0.5)).norm() < 1e-15);
  BOOST_TEST((b.minimum_image(Vec2(4.0, 1.0)) - Vec2(4.0, 1.0)).norm() < 1e-15);
  for (double x = -25; x < 25; x += 0.37) {
    const Vec2 m = b.minimum_image(Vec2(x, x / 3));
    BOOST_TEST(std::abs(m.x()) <= 5.0);
    BOOST_TEST(std::abs(m.y()) <= 2.0);
    BOOST_TEST(std::abs(std::remainder(m.x() - x, 10.0)) < 1e-12);
  }
}

BOOST_AUTO_TEST_CASE(wrap_counts_crossings) {
  const Box b = Box::periodic(10.0, 4.0, Vec2(-5.0, -2.0));
  double x = 12.0, y = -7.0;
  std::int32_t ix = 0, iy = 0;
  b.wrap(x, y, ix, iy);
  BOOST_TEST(std::abs(x - 2.0) < 1e-15);
  BOOST_TEST(std::abs(y - 1.0) < 1e-15);
  BOOST_TEST(ix == 1);
  BOOST_TEST(iy == -2);
  BOOST_TEST(std::abs(x + ix * 10.0 - 12.0) < 1e-15);  // unwrapped position kept
  double xe = 5.0, ye = 0.0;  // exactly on the upper side: folds to the lower
  std::int32_t jx = 0, jy = 0;
  b.wrap(xe, ye, jx, jy);
  BOOST_TEST(xe == -5.0);
  BOOST_TEST(jx == 1);
}

BOOST_AUTO_TEST_CASE(a_runaway_point_becomes_nan_for_the_guard) {
  // A million box lengths is still wrapped; beyond it (a blown-up state)
  // the point turns NaN instead of overflowing its image count.
  const Box b = Box::periodic(10.0, 4.0, Vec2(-5.0, -2.0));
  double x = 1e6 * 10.0 - 5.0 + 3.0, y = 0.5;
  std::int32_t ix = 0, iy = 0;
  b.wrap(x, y, ix, iy);
  BOOST_TEST(std::abs(x + 2.0) < 1e-6);
  BOOST_TEST(ix == 1000000);
  for (const double far : {1e300, -1e12, std::numeric_limits<double>::infinity()}) {
    double fx = 0.0, fy = far;
    std::int32_t jx = 7, jy = 7;
    b.wrap(fx, fy, jx, jy);
    BOOST_TEST((std::isnan(fx) && std::isnan(fy)));
    BOOST_TEST((jx == 7 && jy == 7));  // counts untouched
  }
}

BOOST_AUTO_TEST_CASE(boxes_too_small_for_minimum_image_are_refused) {
  const Box b = Box::periodic(10.0, 10.0);
  BOOST_CHECK_NO_THROW(b.require_minimum_image(5.0));
  BOOST_CHECK_THROW(b.require_minimum_image(5.1), InvalidArgument);
  BOOST_CHECK_THROW(Box::periodic(0.0, 1.0), InvalidArgument);
  BOOST_CHECK_THROW(Box::walls(1.0, NAN), InvalidArgument);
  BOOST_CHECK_NO_THROW(Box::walls(1.0, 1.0).require_minimum_image(100.0));  // not periodic
}

BOOST_AUTO_TEST_SUITE_END()
