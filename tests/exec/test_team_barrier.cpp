// TeamBarrier: no thread passes before every thread has arrived, and each
// sees the others' writes from before the barrier.
#include "polydem/exec/team_barrier.hpp"

#include <boost/test/unit_test.hpp>

#include <atomic>
#include <chrono>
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

// A team of one passes at once and leaves no trace: had wait(1) counted its
// arrivals, the count would be off by three, and the two threads below
// would never be released (the test then fails on the time limit instead
// of hanging) or one would pass before the other arrived.
BOOST_AUTO_TEST_CASE(one_thread_does_not_wait_or_count) {
  TeamBarrier barrier;
  for (int k = 0; k < 3; ++k) barrier.wait(1);
  std::atomic<int> arrived{0}, passed{0};
  std::atomic<bool> early{false};
  auto member = [&] {
    arrived.fetch_add(1);
    barrier.wait(2);
    if (arrived.load() < 2) early = true;
    passed.fetch_add(1);
  };
  std::thread first(member);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the first waits alone for a while
  BOOST_TEST(passed.load() == 0);
  std::thread second(member);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (passed.load() < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const bool released = passed.load() == 2;
  BOOST_TEST(released);
  BOOST_TEST(!early.load());
  if (!released) {  // stuck for good: report and leave without joining
    first.detach();
    second.detach();
    return;
  }
  first.join();
  second.join();
}

BOOST_AUTO_TEST_SUITE_END()
