// ThreadPool: every rank runs each job exactly once, the caller returns only
// after all have, writes before a job are seen in it and writes in it after
// it returns, and workers that went to sleep between jobs wake for the next
// (also with more threads than cores, and with polls = 0: always asleep).
#include "polydem/exec/thread_pool.hpp"

#include <boost/test/unit_test.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <sched.h>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <thread>
#include <vector>

using namespace polydem;

BOOST_AUTO_TEST_SUITE(exec_thread_pool)

BOOST_AUTO_TEST_CASE(each_rank_once_per_job_and_writes_are_seen_both_ways) {
  for (const unsigned threads : {1u, 2u, 3u, 5u}) {
    for (const unsigned polls : {0u, 16u, 2000u}) {
      ThreadPool pool(threads, polls);
      BOOST_TEST(pool.size() == threads);
      std::vector<long> slot(threads, 0);  // plain memory: the pool orders it
      long input = 0, wrong = 0;
      const int jobs = threads > 2 ? 300 : 2000;
      for (int j = 1; j <= jobs; ++j) {
        input = j;
        auto job = [&](unsigned rank) { slot[rank] += input; };
        pool.run(job);
        // Every rank added j exactly once: slot = 1 + 2 + ... + j.
        for (unsigned r = 0; r < threads; ++r) wrong += slot[r] != static_cast<long>(j) * (j + 1) / 2;
        if (j % 97 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));  // let the workers fall asleep
      }
      BOOST_TEST(wrong == 0, "threads " << threads << ", polls " << polls);
    }
  }
}

BOOST_AUTO_TEST_CASE(a_pool_never_used_or_only_started_ends_cleanly) {
  { ThreadPool unused(4, 2000); }
  {
    ThreadPool started(4, 2000);
    started.start();
    started.start();  // a second start is nothing
  }
  BOOST_TEST(usable_cores() >= 1u);
}

// The provenance's words: all of the host's cores, or the part a binding
// leaves ("1 of 2 cores usable", as under mpirun's one core per rank). The
// binding is made here on this thread (sched_getaffinity(0) reads the
// calling thread's mask) and undone.
BOOST_AUTO_TEST_CASE(cores_text_names_the_usable_part_of_the_host) {
  const unsigned host = host_cores(), usable = usable_cores();
  BOOST_TEST(usable <= host);
  const std::string all = host == 1 ? "1 core" : std::to_string(host) + " cores";
  BOOST_TEST(cores_text() == (usable == host ? all : std::to_string(usable) + " of " + std::to_string(host) + " cores usable"));
#ifdef __linux__
  cpu_set_t was;
  CPU_ZERO(&was);
  BOOST_REQUIRE(sched_getaffinity(0, sizeof(was), &was) == 0);
  int first = 0;
  while (!CPU_ISSET(first, &was)) ++first;
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(first, &one);
  BOOST_REQUIRE(sched_setaffinity(0, sizeof(one), &one) == 0);
  const unsigned bound = usable_cores();
  const std::string text = cores_text();
  BOOST_REQUIRE(sched_setaffinity(0, sizeof(was), &was) == 0);
  BOOST_TEST(bound == 1u);
  BOOST_TEST(text == (host == 1 ? all : "1 of " + std::to_string(host) + " cores usable"));
  BOOST_TEST(usable_cores() == usable);
#endif
}

// Ranks run side by side, not one after another: rank 0 waits (bounded)
// until every other rank has checked in, which only concurrent ranks can do.
BOOST_AUTO_TEST_CASE(ranks_run_at_the_same_time) {
  ThreadPool pool(3, 2000);
  std::atomic<unsigned> in{0};
  bool all = false;
  auto job = [&](unsigned rank) {
    if (rank != 0) {
      in.fetch_add(1);
      return;
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (in.load() < 2 && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
    all = in.load() == 2;
  };
  pool.run(job);
  BOOST_TEST(all);
}

// A process forked after the workers started has none of them (Python's
// multiprocessing forks): its pool starts new ones instead of waiting
// forever for the parent's, and it ends without joining them.
BOOST_AUTO_TEST_CASE(a_forked_child_runs_jobs_with_workers_of_its_own) {
  ThreadPool pool(3, 2000);
  std::vector<long> slot(3, 0);
  auto job = [&](unsigned rank) { ++slot[rank]; };
  pool.run(job);
  const pid_t child = fork();
  if (child == 0) {
    for (int k = 0; k < 100; ++k) pool.run(job);
    _exit(slot[0] == 101 && slot[1] == 101 && slot[2] == 101 ? 0 : 1);
  }
  BOOST_REQUIRE(child > 0);
  int status = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  pid_t done = 0;
  while ((done = waitpid(child, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (done == 0) kill(child, SIGKILL), waitpid(child, &status, 0);
  BOOST_TEST(done == child, "the forked child hung");
  BOOST_TEST((WIFEXITED(status) && WEXITSTATUS(status) == 0));
  pool.run(job);  // the parent's workers go on
  BOOST_TEST(slot[1] == 2);
}

BOOST_AUTO_TEST_SUITE_END()
