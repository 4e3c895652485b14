// TeamBarrier: a barrier for the threads of one parallel region that waits
// by spinning on one cache line, for the brute-force team's steps of a few
// tens of microseconds, where a cache line's round trip costs less than
// a futex-based barrier (docs/PERFORMANCE.md has the measurements).
//
// A generation counter: each thread notes the generation, counts itself in,
// and the last to arrive resets the count and opens the next generation;
// the others wait until it changes. The count's read-modify-writes
// (acquire-release) and the generation's release store and acquire loads
// order every thread's writes before the barrier ahead of every thread's
// reads after it. After a number of polls fixed at construction (a few
// thousand while the team has a core per thread, a handful when it
// outnumbers the cores) a waiter sleeps until woken.
#pragma once

#include "polydem/exec/thread_pool.hpp"

#include <atomic>

namespace polydem {

/// A reusable barrier for a team of threads (above).
class TeamBarrier {
 public:
  /// `polls`: a waiter's polls of the line before it sleeps.
  explicit TeamBarrier(unsigned polls = kPolls) : polls_(polls) {}
  /// Waits until `threads` threads (the same number from each) have called
  /// wait(); returns at once for one thread.
  void wait(unsigned threads) {
    if (threads <= 1) return;
    const unsigned generation = line_.generation.load(std::memory_order_acquire);
    if (line_.arrived.fetch_add(1, std::memory_order_acq_rel) + 1 == threads) {
      line_.arrived.store(0, std::memory_order_relaxed);
      line_.generation.store(generation + 1, std::memory_order_seq_cst);
      wake_waiters(line_.generation, line_.sleepers);
      return;
    }
    await_change(line_.generation, generation, polls_, line_.sleepers);  // long waits sleep (a futex)
  }

  /// The polls of a team with a core per thread: about 20-100 us of pause.
  static constexpr unsigned kPolls = 2000;

 private:
  unsigned polls_;
  struct alignas(64) Line {  // both counters on one line: a 2-thread barrier moves it twice
    std::atomic<unsigned> arrived{0};
    std::atomic<unsigned> generation{0};
    std::atomic<unsigned> sleepers{0};  // waiters asleep in await_change()
  };
  Line line_;
};

}  // namespace polydem
