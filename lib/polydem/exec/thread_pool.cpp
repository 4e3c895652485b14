#include "polydem/exec/thread_pool.hpp"

#include "polydem/exec/wait_slice.hpp"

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
  return host_cores();
}

unsigned host_cores() { return std::max(std::thread::hardware_concurrency(), 1u); }

std::string cores_text() {
  const unsigned usable = usable_cores(), host = std::max(host_cores(), usable);
  if (usable < host) return std::to_string(usable) + " of " + std::to_string(host) + " cores usable";
  return host == 1 ? "1 core" : std::to_string(host) + " cores";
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
    done_.sleepers.store(0, std::memory_order_relaxed);
  }
  if (!workers_.empty() || threads_ == 1) return;
  owner_ = getpid();
  workers_.reserve(threads_ - 1);
  for (unsigned r = 1; r < threads_; ++r) workers_.emplace_back([this, r] { work(r); });
}

// The job and its context are written before the generation's increment
// (release) and read after a worker sees it (acquire); both sides wait in
// await_change().
void ThreadPool::run_job(Job job, void* context) {
  start();
  const unsigned helpers = threads_ - 1;
  job_ = job;
  context_ = context;
  done_.count.store(0, std::memory_order_relaxed);  // every worker is done with the last job
  start_.generation.fetch_add(1, std::memory_order_seq_cst);
  wake_waiters(start_.generation, start_.sleepers);
  job(context, 0);
  for (unsigned d = done_.count.load(std::memory_order_acquire); d != helpers;)
    d = await_change(done_.count, d, polls_, done_.sleepers);
}

void ThreadPool::work(unsigned rank) {
  // A worker waits for the caller at every step: woken, it should run at
  // once, not after another program's slice (exec/wait_slice.hpp).
  const exec::WaitSlice slice(exec::WaitSlice::kTeamUs);
  unsigned seen = 0;
  for (;;) {
    seen = await_change(start_.generation, seen, polls_, start_.sleepers);
    if (start_.stop.load(std::memory_order_relaxed)) return;
    job_(context_, rank);
    // The caller waits for every worker before the next job, so no worker
    // can miss a generation.
    done_.count.fetch_add(1, std::memory_order_seq_cst);
    wake_waiters(done_.count, done_.sleepers);
  }
}

}  // namespace polydem
