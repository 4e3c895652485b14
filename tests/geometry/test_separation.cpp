// separation_bound: never above the true distance (computed here from
// vertex-to-edge distances), positive for every separated polygon pair
// (separating axis theorem), not positive for overlapping ones, exact for
// discs and for faces that meet square on; the narrow phase's own gap of a
// pair it finds apart (ContactGeometry::gap) never above the distance either.
#include "polydem/geometry/separation.hpp"
#include "polydem/geometry/shapes.hpp"
#include "support/random_pairs.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <vector>

using namespace polydem;
using polydem::testing::Rng;

namespace {

double point_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double s = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + s * ab)).norm();
}

std::vector<Vec2> world(const ConvexPolygon& p, const Transform& x) {
  std::vector<Vec2> w;
  for (const Vec2& v : p.vertices()) w.push_back(x.position + x.rotation.apply(v));
  return w;
}

// Distance between the boundaries of two polygons known to be apart.
double polygon_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double d = INFINITY;
  for (std::size_t k = 0; k < b.size(); ++k)
    for (const Vec2& v : a) d = std::min(d, point_segment(v, b[k], b[(k + 1) % b.size()]));
  for (std::size_t k = 0; k < a.size(); ++k)
    for (const Vec2& v : b) d = std::min(d, point_segment(v, a[k], a[(k + 1) % a.size()]));
  return d;
}

bool inside(const Vec2& p, const std::vector<Vec2>& poly) {
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec2 e = poly[(k + 1) % poly.size()] - poly[k];
    if (cross(e, p - poly[k]) < 0.0) return false;
  }
  return true;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(geometry_separation)

BOOST_AUTO_TEST_CASE(discs_exact) {
  const Shape a = Disc(0.5), b = Disc(0.8);
  const Transform xa(Vec2(1, 2), Rot::from_angle(0.3)), xb(Vec2(4, 6), Rot::from_angle(-1.0));
  BOOST_TEST(std::abs(separation_bound(a, xa, b, xb) - (5.0 - 1.3)) < 1e-14);
}

BOOST_AUTO_TEST_CASE(parallel_faces_exact) {
  // Two 1 x 5 rods side by side, 0.3 m apart, one shifted along its length.
  const Shape r = paper_rectangle(5.0);
  const Transform xa(Vec2(0, 0), Rot::from_angle(0.0)), xb(Vec2(1.7, 1.3), Rot::from_angle(0.0));
  BOOST_TEST(std::abs(separation_bound(r, xa, r, xb) - 0.3) < 1e-14);
}

BOOST_AUTO_TEST_CASE(random_polygon_pairs_bound_the_distance) {
  const auto pool = polydem::testing::shape_pool(7);
  Rng rng(11);
  int apart = 0, overlapping = 0;
  double gap_sum = 0.0;  // of the narrow phase's gap over the distance
  for (int k = 0; k < 20000; ++k) {
    const ConvexPolygon& pa = pool[static_cast<std::size_t>(rng.integer(0, int(pool.size()) - 1))];
    const ConvexPolygon& pb = pool[static_cast<std::size_t>(rng.integer(0, int(pool.size()) - 1))];
    const double reach = pa.bounding_radius() + pb.bounding_radius();
    const Transform xa(Vec2(rng.uniform(-1, 1), rng.uniform(-1, 1)), Rot::from_angle(rng.uniform(-M_PI, M_PI)));
    const double r = rng.uniform(0.2, 1.3) * reach, phi = rng.uniform(-M_PI, M_PI);
    const Transform xb(xa.position + r * Vec2(std::cos(phi), std::sin(phi)), Rot::from_angle(rng.uniform(-M_PI, M_PI)));
    const double bound = separation_bound(pa, xa, pb, xb);
    BOOST_REQUIRE(std::isfinite(bound));
    // Symmetric in the roles of the two bodies.
    BOOST_TEST(std::abs(bound - separation_bound(pb, xb, pa, xa)) <= 1e-12 * reach);
    const ContactGeometry g = collide(pa, xa, pb, xb);
    if (g.touching) {
      ++overlapping;
      BOOST_TEST(bound <= 1e-12 * reach);
    } else {
      BOOST_TEST(g.gap >= 0.0);  // the narrow phase's own bound (the force pass's certificates)
      const auto wa = world(pa, xa), wb = world(pb, xb);
      bool nested = false;
      for (const Vec2& v : wa) nested |= inside(v, wb);
      for (const Vec2& v : wb) nested |= inside(v, wa);
      if (nested) continue;  // touching within the narrow phase's tolerance
      ++apart;
      const double dist = polygon_distance(wa, wb);
      BOOST_TEST(bound <= dist + 1e-12 * reach);
      BOOST_TEST(bound > 0.0);  // a separating axis is always among the edge normals
      BOOST_TEST(g.gap <= dist + 1e-12 * reach);
      BOOST_TEST(g.gap > 0.0);
      gap_sum += g.gap / dist;
    }
  }
  BOOST_TEST(apart > 2000);
  BOOST_TEST(overlapping > 2000);
  // The narrow phase stops at the first separating axis: a weaker bound
  // than the best axis's, but not a useless one.
  BOOST_TEST(gap_sum / apart > 0.3);
}

BOOST_AUTO_TEST_CASE(disc_polygon_pairs_bound_the_distance) {
  const Shape rod = paper_rectangle(4.0), disc = Disc(0.7);
  Rng rng(5);
  const auto corners = world(rod.polygon(), Transform(Vec2(0, 0), Rot::from_angle(0.4)));
  for (int k = 0; k < 5000; ++k) {
    const Vec2 c(rng.uniform(-4, 4), rng.uniform(-4, 4));
    const Transform xr(Vec2(0, 0), Rot::from_angle(0.4)), xd(c, Rot::from_angle(rng.uniform(-3, 3)));
    double to_rod = INFINITY;
    for (std::size_t e = 0; e < 4; ++e) to_rod = std::min(to_rod, point_segment(c, corners[e], corners[(e + 1) % 4]));
    const double dist = inside(c, corners) ? 0.0 : std::max(0.0, to_rod - 0.7);
    const double bound = separation_bound(rod, xr, disc, xd);
    BOOST_TEST(bound <= dist + 1e-12);
    if (dist == 0.0) BOOST_TEST(bound <= 1e-12);
    for (const ContactGeometry& g : {collide(rod, xr, disc, xd), collide(disc, xd, rod, xr)}) {
      if (!g.touching) BOOST_TEST((g.gap >= 0.0 && g.gap <= dist + 1e-12));
      if (dist > 0.1) BOOST_TEST(g.gap > 0.0);
    }
  }
  // Two discs: the gap is the distance.
  const Shape small = Disc(0.3);
  const ContactGeometry g = collide(disc, Transform(Vec2(1, 1), Rot::from_angle(0)), small,
                                    Transform(Vec2(4, 5), Rot::from_angle(2)));
  BOOST_TEST(!g.touching);
  BOOST_TEST(std::abs(g.gap - (5.0 - 1.0)) < 1e-14);
}

BOOST_AUTO_TEST_SUITE_END()
