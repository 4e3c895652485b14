// G(r), Q(r) and S on the known configuration (support/scenes.hpp), against
// the definitions evaluated by hand.
#include "polydem/observe/structure.hpp"
#include "support/scenes.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>

using namespace polydem;

BOOST_AUTO_TEST_SUITE(observe_structure)

BOOST_AUTO_TEST_CASE(radial_distribution_and_orientation) {
  const System s = polydem::testing::known_clusters_scene();
  const auto contacts = find_contacts(s);
  const Clusters c = find_clusters(s.particles().size(), contacts);
  RadialBins bins;
  bins.r_max = 10.0;
  bins.bins = 40;  // width 0.25 m
  const RadialProfile prof = radial_structure(s, c, bins);
  // Connected pairs: stack 0.95, 0.95, 1.9 (aligned); boundary pair 4.9
  // (aligned); T 2.95 (perpendicular). Ordered pairs count twice.
  const double n = 10.0, rho = n / 1600.0, w = 0.25;
  auto expected_g = [&](int k, double ordered_pairs) {
    const double shell = M_PI * (std::pow((k + 1) * w, 2) - std::pow(k * w, 2));
    return ordered_pairs / (n * shell * rho);
  };
  for (int k = 0; k < 40; ++k) {
    const double pairs = k == 3 ? 4.0 : (k == 7 || k == 11 || k == 19) ? 2.0 : 0.0;
    BOOST_TEST(prof.pairs[static_cast<std::size_t>(k)] == static_cast<std::size_t>(pairs));
    BOOST_TEST(prof.g[static_cast<std::size_t>(k)] == expected_g(k, pairs), boost::test_tools::tolerance(1e-12));
    const double q = prof.q[static_cast<std::size_t>(k)];
    if (pairs == 0.0) BOOST_TEST(std::isnan(q));
    else if (k == 11) BOOST_TEST(q == -1.0, boost::test_tools::tolerance(1e-12));
    else BOOST_TEST(q == 1.0, boost::test_tools::tolerance(1e-12));
  }
  bins.bins = 0;
  BOOST_CHECK_THROW(radial_structure(s, c, bins), InvalidArgument);
}

BOOST_AUTO_TEST_CASE(nematic_order_at_contact) {
  const System s = polydem::testing::known_clusters_scene();
  // Seven particles have contacts: five aligned (Q = 1), the T's two
  // perpendicular (Q = -1): S = (5 - 2) / 7.
  BOOST_TEST(polydem::nematic_order_at_contact(s, find_contacts(s)) == 3.0 / 7.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(polydem::nematic_order_at_contact(s, {}) == 0.0);
}

BOOST_AUTO_TEST_CASE(orientation_is_nematic_not_polar) {
  // Q and S use 2 theta: a rectangle turned by pi is the same rectangle.
  SystemParams sp;
  sp.box = Box::periodic(40.0, 40.0);
  System s(sp);
  const auto r = s.add_shape(paper_rectangle(5.0), 1.0);
  s.add_particle(r, Pose(10.0, 10.0, 0.0));
  s.add_particle(r, Pose(10.0, 10.95, M_PI));
  s.add_particle(r, Pose(10.0, 11.9, 0.3));  // touches the second, tilted by 0.3 rad
  const auto contacts = find_contacts(s);
  BOOST_TEST_REQUIRE(contacts.size() == 2u);
  // Particle 0: cos 0 = 1; 1: (1 + cos 0.6)/2 (as pi - 0.3 ~ -0.3 nematically); 2: cos 0.6.
  const double q = std::cos(0.6);
  BOOST_TEST(polydem::nematic_order_at_contact(s, contacts) == (1.0 + 0.5 * (1.0 + q) + q) / 3.0,
             boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_SUITE_END()
