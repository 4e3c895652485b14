// Contacts and clusters on hand-built configurations whose answer is known:
// a stack of three rectangles, a pair joined through the periodic boundary,
// a T, an isolated body and a pair overlapping by less than the paper's
// 1e-6 m^2 (not connected).
#include "polydem/geometry/shapes.hpp"
#include "polydem/observe/clusters.hpp"
#include "support/scenes.hpp"

#include <boost/test/unit_test.hpp>

using namespace polydem;

BOOST_AUTO_TEST_SUITE(observe_clusters)

BOOST_AUTO_TEST_CASE(contacts_of_the_known_configuration) {
  const System s = polydem::testing::known_clusters_scene();
  const auto contacts = find_contacts(s);
  // stack: 0-1, 1-2 (0.25 m^2 each); boundary pair 3-4 (0.1 m^2); T 5-6 (0.05 m^2)
  BOOST_TEST_REQUIRE(contacts.size() == 4u);
  auto area_of = [&](std::uint32_t a, std::uint32_t b) {
    for (const Contact& c : contacts)
      if (s.particles().id[c.i] == std::min(a, b) && s.particles().id[c.j] == std::max(a, b)) return c.area;
    return -1.0;
  };
  BOOST_TEST(area_of(0, 1) == 0.25, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(area_of(1, 2) == 0.25, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(area_of(3, 4) == 0.1, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(area_of(5, 6) == 0.05, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(area_of(8, 9) == -1.0);  // 5e-7 m^2: below the threshold
  // With a lower threshold the shallow pair is a contact too.
  BOOST_TEST(find_contacts(s, 1e-7).size() == 5u);
  BOOST_CHECK_THROW(find_contacts(s, 0.0), InvalidArgument);
}

BOOST_AUTO_TEST_CASE(clusters_of_the_known_configuration) {
  const System s = polydem::testing::known_clusters_scene();
  const Clusters c = find_clusters(s.particles().size(), find_contacts(s));
  // {0,1,2}, {3,4}, {5,6}, {7}, {8}, {9}
  BOOST_TEST(c.count() == 6u);
  BOOST_TEST(c.multi() == 3u);
  BOOST_TEST(c.largest == 3u);
  const auto h = c.size_histogram();
  BOOST_TEST_REQUIRE(h.size() == 4u);
  BOOST_TEST(h[1] == 3u);
  BOOST_TEST(h[2] == 2u);
  BOOST_TEST(h[3] == 1u);
  auto label = [&](std::uint32_t id) { return c.label[s.index_of(id)]; };
  BOOST_TEST(label(0) == label(2));
  BOOST_TEST(label(3) == label(4));  // through the boundary
  BOOST_TEST(label(0) != label(3));
  BOOST_TEST(label(8) != label(9));
}

BOOST_AUTO_TEST_CASE(union_find_on_a_chain_and_a_ring) {
  // A chain 0-1-...-9 given in reverse order and a ring 10..14.
  std::vector<Contact> cs;
  for (std::uint32_t k = 9; k >= 1; --k) cs.push_back({k - 1, k, 1.0, Vec2::Zero()});
  for (std::uint32_t k = 10; k < 15; ++k) cs.push_back({std::min(k, k == 14 ? 10u : k + 1), std::max(k, k == 14 ? 10u : k + 1), 1.0, Vec2::Zero()});
  const Clusters c = find_clusters(20, cs);
  BOOST_TEST(c.count() == 7u);  // chain, ring, 5 singletons
  BOOST_TEST(c.largest == 10u);
  BOOST_TEST(c.label[0] == 0u);  // numbered by lowest slot
  BOOST_TEST(c.label[10] == 1u);
  BOOST_CHECK_THROW(find_clusters(5, cs), InvalidArgument);
}

BOOST_AUTO_TEST_SUITE_END()
