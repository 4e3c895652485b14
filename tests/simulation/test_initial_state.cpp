// Initial states: a random gas is placed without overlaps inside its box,
// with zero total momentum, velocities of the asked spread, and the same
// gas from the same seed; impossible requests are refused by name.
#include "polydem/core/error.hpp"
#include "polydem/geometry/shapes.hpp"
#include "polydem/simulation/initial_state.hpp"
#include "polydem/simulation/system.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <string>

using namespace polydem;

namespace {

System gas(std::uint64_t seed, double phi, bool walls, int n = 400) {
  SystemParams probe_params;
  System probe(probe_params);
  probe.add_shape(paper_rectangle(3.0), 1.0);
  const std::vector<std::uint32_t> shapes(static_cast<std::size_t>(n), 0);
  const double side = box_side_for(probe, shapes, phi);
  SystemParams sp;
  sp.box = walls ? Box::walls(side, side) : Box::periodic(side, side);
  System s(sp);
  s.add_shape(paper_rectangle(3.0), 1.0);
  GasParams gp;
  gp.seed = seed;
  gp.velocity_sigma = 2.0;
  gp.angular_velocity_sigma = 0.5;
  add_random_gas(s, shapes, gp);
  return s;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(simulation_initial_state)

BOOST_AUTO_TEST_CASE(the_box_holds_the_area_fraction_asked_for) {
  SystemParams sp;
  System s(sp);
  s.add_shape(paper_rectangle(3.0), 1.0);
  const std::vector<std::uint32_t> shapes(100, 0);
  BOOST_TEST(box_side_for(s, shapes, 0.25) == std::sqrt(100 * 3.0 / 0.25), boost::test_tools::tolerance(1e-14));
  BOOST_CHECK_THROW(box_side_for(s, shapes, 0.0), InvalidArgument);
  BOOST_CHECK_THROW(box_side_for(s, shapes, 1.5), InvalidArgument);
}

BOOST_AUTO_TEST_CASE(a_random_gas_has_no_overlaps_no_momentum_and_the_asked_spread) {
  for (const bool walls : {false, true}) {
    BOOST_TEST_CONTEXT((walls ? "walls" : "periodic")) {
      const System s = gas(7, 0.2, walls);
      const Particles& p = s.particles();
      BOOST_TEST(p.size() == 400u);
      const Box& box = s.params().box;
      std::size_t touching = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        BOOST_TEST((p.x[i] >= box.lower.x() && p.x[i] <= box.lower.x() + box.size.x()));
        for (std::size_t j = i + 1; j < p.size(); ++j) {
          Vec2 d(p.x[j] - p.x[i], p.y[j] - p.y[i]);
          if (box.is_periodic()) d = box.minimum_image(d);
          if (d.norm() > 2.0 * s.shape(0).bounding_radius()) continue;
          const Pose a(p.x[i], p.y[i], p.angle[i]), b(p.x[i] + d.x(), p.y[i] + d.y(), p.angle[j]);
          touching += collide(s.shape(0), a, s.shape(0), b, GeometryTolerances{}, false).touching;
        }
      }
      BOOST_TEST(touching == 0u);
      // Zero total momentum (equal masses: the mean velocity) to round-off.
      const Vec2 P = s.momentum();
      BOOST_TEST(P.norm() <= 1e-12 * p.mass[0] * 2.0 * static_cast<double>(p.size()));
      // Each component's spread is 2 m/s, within four standard errors of 400 samples.
      double sum2 = 0.0;
      for (std::size_t i = 0; i < p.size(); ++i) sum2 += p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i];
      const double sigma = std::sqrt(sum2 / (2.0 * static_cast<double>(p.size())));
      BOOST_TEST(std::abs(sigma - 2.0) < 4.0 * 2.0 / std::sqrt(2.0 * 800.0));
    }
  }
}

BOOST_AUTO_TEST_CASE(the_same_seed_gives_the_same_gas_and_another_seed_another) {
  const System a = gas(11, 0.1, false, 100), b = gas(11, 0.1, false, 100), c = gas(12, 0.1, false, 100);
  BOOST_TEST(a.particles().x == b.particles().x);
  BOOST_TEST(a.particles().vy == b.particles().vy);
  BOOST_TEST(a.particles().omega == b.particles().omega);
  BOOST_TEST(a.particles().x != c.particles().x);
}

BOOST_AUTO_TEST_CASE(impossible_requests_are_refused_by_name) {
  SystemParams open;
  System s(open);
  s.add_shape(Disc(0.5), 1.0);
  GasParams gp;
  try {
    add_random_gas(s, {0, 0}, gp);
    BOOST_FAIL("an open box was accepted");
  } catch (const InvalidArgument& e) {
    BOOST_TEST(std::string(e.what()).find("open") != std::string::npos, e.what());
  }
  // A jammed box: 0.9 of the area asked for discs.
  SystemParams sp;
  sp.box = Box::periodic(10.0, 10.0);
  System t(sp);
  t.add_shape(Disc(0.5), 1.0);
  const std::vector<std::uint32_t> many(static_cast<std::size_t>(0.9 * 100.0 / (M_PI * 0.25)), 0);
  gp.attempts_per_particle = 200;
  try {
    add_random_gas(t, many, gp);
    BOOST_FAIL("a jammed gas was placed");
  } catch (const InvalidArgument& e) {
    BOOST_TEST(std::string(e.what()).find("area fraction") != std::string::npos, e.what());
  }
  BOOST_CHECK_THROW(add_random_gas(t, {3}, gp), InvalidArgument);  // no such shape
}

BOOST_AUTO_TEST_SUITE_END()
