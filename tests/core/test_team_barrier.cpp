// TeamBarrier: no thread passes before every thread has arrived, and each
// sees the others' writes from before the barrier.
#include "polydem/core/team_barrier.hpp"

#include <boost/test/unit_test.hpp>

#include <thread>
#include <vector>

using namespace polydem;

BOOST_AUTO_TEST_SUITE(core_team_barrier)

BOOST_AUTO_TEST_CASE(no_thread_passes_early_and_writes_are_seen) {
  // Round r: each thread writes r to its own slot (plain, non-atomic
  // memory), waits, reads every slot (all must hold r), waits again before
  // the next round's writes. Three threads also exercise the yielding
  // wait when there are more threads than cores.
  for (const unsigned threads : {2u, 3u}) {
    TeamBarrier barrier;
    const int rounds = threads == 2 ? 20000 : 2000;
    std::vector<long> slot(threads, -1), wrong(threads, 0);
    std::vector<std::thread> team;
    for (unsigned me = 0; me < threads; ++me)
      team.emplace_back([&, me] {
        for (int r = 0; r < rounds; ++r) {
          slot[me] = r;
          barrier.wait(threads);
          for (unsigned u = 0; u < threads; ++u) wrong[me] += slot[u] != r;
          barrier.wait(threads);
        }
      });
    for (std::thread& t : team) t.join();
    for (unsigned me = 0; me < threads; ++me) BOOST_TEST(wrong[me] == 0);
  }
}

BOOST_AUTO_TEST_CASE(one_thread_does_not_wait) {
  TeamBarrier barrier;
  for (int k = 0; k < 3; ++k) barrier.wait(1);  // would hang if it counted arrivals
  BOOST_TEST(true);
}

BOOST_AUTO_TEST_SUITE_END()
