#include "polydem/exec/thread_pool.hpp"

#include <algorithm>

#include <unistd.h>

#ifdef __linux__
#include <sched.h>
#endif

namespace polydem {

unsigned usable_cores() {
#ifdef __linux__
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return static_cast<unsigned>(std::max(CPU_COUNT(&set), 1));
#endif
  return std::max(std::thread::hardware_concurrency(), 1u);
}

ThreadPool::ThreadPool(unsigned threads, unsigned polls) : threads_(std::max(threads, 1u)), polls_(polls) {}

namespace {
// A forked child's copies of its parent's thread handles: never joined or
// destroyed (their threads do not exist here).
void abandon(std::vector<std::thread>& workers) {
  new std::vector<std::thread>(std::move(workers));  // NOLINT: leaked on purpose
  workers.clear();
}
}  // namespace

ThreadPool::~ThreadPool() {
  if (workers_.empty()) return;
  if (getpid() != owner_) {
    abandon(workers_);
    return;
  }
  start_.stop.store(true, std::memory_order_relaxed);
  start_.generation.fetch_add(1, std::memory_order_seq_cst);
  start_.generation.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::start() {
  if (!workers_.empty() && getpid() != owner_) {
    abandon(workers_);
    start_.generation.store(0, std::memory_order_relaxed);
    start_.sleepers.store(0, std::memory_order_relaxed);
    done_.count.store(0, std::memory_order_relaxed);
    done_.caller_asleep.store(false, std::memory_order_relaxed);
  }
  if (!workers_.empty() || threads_ == 1) return;
  owner_ = getpid();
  workers_.reserve(threads_ - 1);
  for (unsigned r = 1; r < threads_; ++r) workers_.emplace_back([this, r] { work(r); });
}

// The job and its context are written before the generation's increment
// (release) and read after a worker sees it (acquire). Sleeping on either
// side is announced before the sleeper's last look (sequentially
// consistent on both sides), so that a waker sees a sleeper or the sleeper
// sees the change, never neither.
void ThreadPool::run_job(Job job, void* context) {
  start();
  const unsigned helpers = threads_ - 1;
  job_ = job;
  context_ = context;
  done_.count.store(0, std::memory_order_relaxed);  // every worker is done with the last job
  start_.generation.fetch_add(1, std::memory_order_seq_cst);
  if (start_.sleepers.load(std::memory_order_seq_cst) > 0) start_.generation.notify_all();
  job(context, 0);
  for (unsigned k = 0; k < polls_; ++k) {
    if (done_.count.load(std::memory_order_acquire) == helpers) return;
    cpu_pause();
  }
  done_.caller_asleep.store(true, std::memory_order_seq_cst);
  for (unsigned d; (d = done_.count.load(std::memory_order_seq_cst)) != helpers;)
    done_.count.wait(d, std::memory_order_seq_cst);
  done_.caller_asleep.store(false, std::memory_order_relaxed);
}

void ThreadPool::work(unsigned rank) {
  unsigned seen = 0;
  for (;;) {
    unsigned g = start_.generation.load(std::memory_order_acquire);
    for (unsigned k = 0; g == seen && k < polls_; ++k) {
      cpu_pause();
      g = start_.generation.load(std::memory_order_acquire);
    }
    if (g == seen) {
      start_.sleepers.fetch_add(1, std::memory_order_seq_cst);
      while ((g = start_.generation.load(std::memory_order_seq_cst)) == seen)
        start_.generation.wait(seen, std::memory_order_seq_cst);
      start_.sleepers.fetch_sub(1, std::memory_order_seq_cst);
    }
    seen = g;
    if (start_.stop.load(std::memory_order_relaxed)) return;
    job_(context_, rank);
    // The caller waits for every worker before the next job, so no worker
    // can miss a generation.
    if (done_.count.fetch_add(1, std::memory_order_seq_cst) + 1 == threads_ - 1 &&
        done_.caller_asleep.load(std::memory_order_seq_cst))
      done_.count.notify_one();
  }
}

}  // namespace polydem
