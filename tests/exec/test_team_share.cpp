// TeamShare: contiguous runs in thread order that cover a loop exactly, and
// shares that move towards the threads' measured speeds.
#include "polydem/exec/team_share.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>
#include <vector>

using namespace polydem;

namespace {

// Every item of [0, count) in exactly one run, the runs in thread order.
void check_cover(const TeamShare& s, std::size_t team, std::size_t count) {
  std::size_t next = 0;
  for (std::size_t t = 0; t < team; ++t) {
    const auto [b, e] = s.range(t, team, count);
    BOOST_TEST(b == next);
    BOOST_TEST(e >= b);
    next = e;
  }
  BOOST_TEST(next == count);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(core_team_share)

BOOST_AUTO_TEST_CASE(runs_cover_the_loop_in_thread_order) {
  for (std::size_t team = 1; team <= 5; ++team) {
    TeamShare s(team);
    for (std::size_t count : {0u, 1u, 2u, 7u, 375u, 1000u}) {
      check_cover(s, team, count);
      check_cover(s, team + 1, count);  // another team size: equal runs
    }
    // Skewed shares still cover.
    std::vector<double> busy(team);
    for (std::size_t t = 0; t < team; ++t) busy[t] = 1.0 + 3.0 * static_cast<double>(t);
    for (int k = 0; k < 10; ++k) s.rebalance(busy);
    for (std::size_t count : {0u, 1u, 7u, 375u}) check_cover(s, team, count);
  }
  const TeamShare equal(4);
  BOOST_TEST(equal.range(1, 4, 100).first == 25u);
  BOOST_TEST(equal.range(1, 4, 100).second == 50u);
}

BOOST_AUTO_TEST_CASE(shares_follow_the_measured_speeds) {
  // Thread 1 runs at half the speed of thread 0: the balanced shares are
  // 2/3 and 1/3, where both threads take the same time.
  TeamShare s(2);
  auto busy_for = [&s] {
    const auto sh = s.shares();
    return std::vector<double>{sh[0] / 2.0, sh[1] / 1.0};  // time = share / speed
  };
  s.rebalance(busy_for());
  BOOST_TEST(s.shares()[0] == 0.5 * 0.5 + 0.5 * (2.0 / 3.0), boost::test_tools::tolerance(1e-12));  // halfway
  for (int k = 0; k < 40; ++k) s.rebalance(busy_for());
  BOOST_TEST(s.shares()[0] == 2.0 / 3.0, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(s.shares()[0] + s.shares()[1] == 1.0, boost::test_tools::tolerance(1e-15));
}

BOOST_AUTO_TEST_CASE(a_stalled_thread_keeps_a_floor_and_bad_times_are_ignored) {
  TeamShare s(2);
  for (int k = 0; k < 50; ++k) s.rebalance(std::vector<double>{1e-6, 1.0});  // thread 1 a million times slower
  BOOST_TEST(s.shares()[1] >= 0.125 * 0.99);  // a quarter of an equal share (renormalised)
  const auto before = s.shares();
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    s.rebalance(std::vector<double>{1.0, bad});
  s.rebalance(std::vector<double>{1.0, 1.0, 1.0});  // wrong size
  BOOST_TEST(s.shares() == before);
}

BOOST_AUTO_TEST_SUITE_END()
