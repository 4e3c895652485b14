// A thread's scheduler slice, shortened while it may wait for another
// thread or process at every step: a team's threads (ThreadPool, System::run)
// and a rank of a gas over MPI (DomainParams::wait_slice_us). Internal.
#pragma once

#include <cstdint>
#include <thread>

#if defined(__linux__)
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace polydem::exec {

// The calling thread's scheduler slice set to `us` microseconds while the
// object lives, and the old attributes back after (Linux's sched_setattr:
// for a normal thread, sched_runtime is its slice under EEVDF, 6.12 and
// later; earlier kernels take the call and ignore the field). A failure
// leaves the thread as it was: the slice only shortens waits. Freed on
// another thread, it leaves that thread alone. On a machine whose cores
// are free, a slice changes nothing: it matters only when another program
// wants the core, and then a thread woken by its partner runs at once
// instead of after that program's slice (about 3 ms).
class WaitSlice {
 public:
  /// The slice a team's threads ask for [us].
  static constexpr double kTeamUs = 100.0;

  explicit WaitSlice(double us) : owner_(std::this_thread::get_id()) {
#if defined(__linux__) && defined(SYS_sched_setattr) && defined(SYS_sched_getattr)
    if (us <= 0.0) return;
    if (syscall(SYS_sched_getattr, 0, &old_, sizeof old_, 0) != 0 || old_.policy != 0) return;  // SCHED_OTHER only
    Attr a = old_;
    a.size = sizeof a;
    a.flags = 0;
    a.runtime = static_cast<std::uint64_t>(us * 1e3);
    set_ = syscall(SYS_sched_setattr, 0, &a, 0) == 0;
#else
    (void)us;
#endif
  }
  ~WaitSlice() {
#if defined(__linux__) && defined(SYS_sched_setattr)
    if (set_ && mine()) {
      old_.size = sizeof old_;
      old_.flags = 0;
      syscall(SYS_sched_setattr, 0, &old_, 0);
    }
#endif
  }
  WaitSlice(const WaitSlice&) = delete;
  WaitSlice& operator=(const WaitSlice&) = delete;

  // Whether the calling thread is the one whose slice this is.
  bool mine() const { return std::this_thread::get_id() == owner_; }

 private:
  // struct sched_attr of <linux/sched/types.h>, version 1 (56 bytes).
  struct Attr {
    std::uint32_t size = sizeof(Attr), policy = 0;
    std::uint64_t flags = 0;
    std::int32_t nice = 0;
    std::uint32_t priority = 0;
    std::uint64_t runtime = 0, deadline = 0, period = 0;
    std::uint32_t util_min = 0, util_max = 0;
  };
  std::thread::id owner_;
  Attr old_{};
  bool set_ = false;
};

}  // namespace polydem::exec
