// ThreadPool: the team's threads, owned by one Executor. The caller is
// rank 0; the pool's workers, started on first use, take ranks 1 to n - 1
// and wait between jobs, first by polling a cache line (a step's serial
// part between two team stages is a few microseconds, shorter than a
// futex's wake-up), then asleep in the kernel after a bounded number of
// polls, so that a worker never holds a core for long when there is no
// work: not after the team's last step, not while one thread takes the
// steps, not when the team outnumbers the cores (then it hardly polls at
// all) or another program holds one of them.
//
// It replaces OpenMP's parallel regions, whose idle threads spin for
// milliseconds after each one (libgomp's default), which on a host whose
// other core is busy cost the steps taken by one thread 30% and the team
// several times its speed (docs/PERFORMANCE.md).
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace polydem {

/// The cores this process may run on (its affinity mask; at least 1).
unsigned usable_cores();

/// The host's online cores (at least 1): what usable_cores() is a part of
/// when a launcher (mpirun, taskset) binds the process.
unsigned host_cores();

/// "2 cores" ("1 core") when the process may use all of the host's, else
/// "1 of 2 cores usable": the words of provenance lines and summaries.
std::string cores_text();

/// One pause of a polling loop (the CPU's spin-wait hint).
inline void cpu_pause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

/// Waits until `a` no longer holds `old` and returns what it holds then:
/// polls it up to `polls` times, then sleeps on it, counted in `sleepers`
/// (the pool's and TeamBarrier's waits). Whoever changes `a` calls
/// wake_waiters() after: a sleeper announces itself before its last look
/// at `a`, a waker looks for sleepers after the change (both sequentially
/// consistent), so one of them sees the other.
inline unsigned await_change(const std::atomic<unsigned>& a, unsigned old, unsigned polls,
                             std::atomic<unsigned>& sleepers) {
  for (unsigned k = 0; k < polls; ++k) {
    const unsigned v = a.load(std::memory_order_acquire);
    if (v != old) return v;
    cpu_pause();
  }
  sleepers.fetch_add(1, std::memory_order_seq_cst);
  unsigned v;
  while ((v = a.load(std::memory_order_seq_cst)) == old) a.wait(old, std::memory_order_seq_cst);
  sleepers.fetch_sub(1, std::memory_order_seq_cst);
  return v;
}

/// After a change to `a`: wakes those asleep in await_change() on it.
inline void wake_waiters(std::atomic<unsigned>& a, const std::atomic<unsigned>& sleepers) {
  if (sleepers.load(std::memory_order_seq_cst) > 0) a.notify_all();
}

/// A fixed team of threads that runs one job at a time (above).
class ThreadPool {
 public:
  /// A pool for teams of `threads` (>= 1; the caller counts as one);
  /// `polls`: a waiter's polls before it sleeps.
  ThreadPool(unsigned threads, unsigned polls);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// The team's size.
  unsigned size() const { return threads_; }
  /// Starts the workers (run() does it when they are not running yet). In
  /// a process forked after they started (the fork has none of them) it
  /// starts new ones, leaving the old handles alone (joining them would
  /// wait forever).
  void start();
  /// Calls job(rank) once for every rank, rank 0 on the calling thread,
  /// and returns when all have returned. A job must not throw (an
  /// exception ends the program, as from an OpenMP region: the others
  /// could be waiting for it). One caller at a time.
  template <class F>
  void run(F& job) {
    run_job([](void* c, unsigned r) noexcept { (*static_cast<F*>(c))(r); }, &job);
  }

 private:
  using Job = void (*)(void*, unsigned) noexcept;
  void run_job(Job job, void* context);
  void work(unsigned rank);
  unsigned threads_, polls_;
  Job job_ = nullptr;
  void* context_ = nullptr;
  struct alignas(64) Line {
    std::atomic<unsigned> generation{0};  // a new job per increment
    std::atomic<unsigned> sleepers{0};    // workers asleep on generation
    std::atomic<bool> stop{false};
  };
  struct alignas(64) Done {
    std::atomic<unsigned> count{0};       // workers done with the job
    std::atomic<unsigned> sleepers{0};    // the caller, asleep on count
  };
  Line start_;
  Done done_;
  std::vector<std::thread> workers_;
  long owner_ = 0;  // the process that started the workers
};

}  // namespace polydem
