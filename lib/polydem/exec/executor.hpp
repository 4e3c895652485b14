// Executor: who runs the stages of a step. Serial, or a team of threads that
// each take a contiguous slice of every loop; the executor alone knows about
// threads (its own ThreadPool), barriers, the threads' shares, the choice between the team and one
// thread, and the clocks behind both. The physics (lib/polydem/simulation,
// integrate, contact) sees a Team: its rank, its slices, and the points where
// the team must wait for each other.
//
// Results never depend on the executor: every stage updates each particle or
// pair on its own, and every sum runs in a fixed order (see System).
#pragma once

#include "polydem/exec/team_barrier.hpp"
#include "polydem/exec/team_choice.hpp"
#include "polydem/exec/team_share.hpp"
#include "polydem/exec/thread_pool.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace polydem {

class Executor;

/// The calling thread's place in the team at work (a team of one when serial).
class Team {
 public:
  /// This thread's rank, 0 to size() - 1.
  std::size_t rank() const { return rank_; }
  /// The number of threads in the team.
  std::size_t size() const { return size_; }
  /// Waits until every thread of the team has arrived (nothing for one).
  void barrier();
  /// Thread 0 runs f while the others wait; all go on after it.
  template <class F>
  void once(F&& f) {
    if (rank_ == 0) f();
    barrier();
  }
  /// The calling thread's slice [first, second) of a loop over `count`
  /// items: equal contiguous slices in rank order.
  std::pair<std::size_t, std::size_t> slice(std::size_t count) const;
  /// Its slice by a share (which may follow the threads' speeds).
  std::pair<std::size_t, std::size_t> slice(const TeamShare& share, std::size_t count) const {
    return share.range(rank_, size_, count);
  }
  /// The largest of every thread's `mine` (the same on every thread; a
  /// barrier). Two calls need a wait between them (a step has one: after
  /// the contacts), or a fast thread could overwrite its value before a
  /// slow one has read it.
  double max(double mine);
  /// The balance clocks (Executor::set_timing): the seconds since the last
  /// mark() are charged to this thread's particle or pair work.
  void mark();
  /// Charges the seconds since mark() to particle work.
  void charge_particles();
  /// Charges the seconds since mark() to pair work.
  void charge_pairs();

 private:
  friend class Executor;
  Team(Executor& e, std::size_t rank, std::size_t size) : exec_(&e), rank_(rank), size_(size) {}
  Executor* exec_;
  std::size_t rank_, size_;
};

/// How steps that a team could take went (SystemParams::threads.probe_every).
struct TeamUse {
  std::uint64_t team = 0;        ///< steps the team took
  std::uint64_t one_thread = 0;  ///< steps one thread took instead
  /// The team's share of those steps (0 when there were none).
  double team_fraction() const {
    return team + one_thread > 0 ? static_cast<double>(team) / static_cast<double>(team + one_thread) : 0.0;
  }
};

/// Runs a step's stages serially or on a team of threads (above).
class Executor {
 public:
  /// `threads` >= 1; `probe_every`: TeamChoice's probing (0: always the team).
  Executor(int threads, int probe_every);

  /// The team's size.
  int threads() const { return threads_; }
  /// Starts the team's threads (that takes milliseconds), so that the
  /// first window the choice times is not charged with it.
  void warm_up();
  /// body(Team&) on a team of threads() threads (the calling thread is
  /// rank 0); returns when every thread is done. body must not throw.
  template <class F>
  void run_team(F&& body);
  /// body(Team&) on the calling thread, as a team of one.
  template <class F>
  void run_serial(F&& body) {
    Team t(*this, 0, 1);
    body(t);
  }

  /// The brute-force team's shares of the particles' blocks and of the pairs.
  const TeamShare& particle_share() const { return shares_->particles; }
  /// The brute-force team's shares of the pairs.
  const TeamShare& pair_share() const { return shares_->pairs; }
  /// The activity-aware team's shares of the awake list (each thread's
  /// particles and their pairs in every stage).
  const TeamShare& awake_share() const { return shares_->awake; }
  /// Whether the team's threads time their work (between two rebalance()s).
  void set_timing(bool on);
  /// Whether they do now.
  bool timing() const { return timing_; }
  /// Moves the brute-force shares towards the threads' measured speeds and
  /// restarts the clocks (called by one thread while the others wait).
  /// `pairs_follow`: each thread takes the pairs of its own particles, so the
  /// particle share moves by particle and pair work together (the pair
  /// share is left as it is); otherwise each share by its own work.
  void rebalance(bool pairs_follow);
  /// The same for the awake share, from each thread's particle and pair
  /// work together (called outside the team).
  void rebalance_awake();

  /// Windows of steps that a team could take, each to the team or to one
  /// thread (TeamChoice: whichever did more work per second lately).
  /// window_team() opens a window of `length` steps when none is open (a
  /// trial's: a quarter of it) and says whose it is; window_chunk() is how
  /// many of its steps to take before the next window_add() (a trial's
  /// are timed every kTrialChunk steps); window_add() counts steps, work
  /// and seconds into it (and into use()). A window that reaches its
  /// length is recorded and closed, and so is a trial that runs at less
  /// than half the other mode's rate once it has taken kTrialChunk steps,
  /// or at less than 0.9 of it after a quarter of its length.
  /// window_close() ends a window early (a run's end, a guard, a reorder),
  /// recording it only if it took at least half of its length or 32 steps
  /// (a shorter one times mostly what every window pays once).
  bool window_team(std::uint64_t length);
  /// Steps to take in the open window before the next window_add() (above).
  std::uint64_t window_chunk() const;
  /// Counts steps, work and seconds into the open window (see above).
  void window_add(std::uint64_t steps, double work, double seconds);
  /// Ends the open window early (see above).
  void window_close();
  /// A trial window's steps between two looks at its clock.
  static constexpr std::uint64_t kTrialChunk = 4;
  /// How the windows' steps went so far.
  TeamUse& use() { return use_; }
  /// How the windows' steps went so far.
  const TeamUse& use() const { return use_; }

 private:
  friend class Team;
  struct alignas(64) Slot {  // one thread's, a cache line apart from the others
    double value = 0.0;      // Team::max
    double particle_busy = 0.0, pair_busy = 0.0, mark = 0.0;  // [s]
  };
  void barrier(std::size_t team);
  // Each thread's particle and/or pair seconds since the clocks started;
  // the clocks taken restart.
  std::vector<double> take_busy(bool particles, bool pairs);
  int threads_;
  std::vector<Slot> slots_;
  struct Shares {
    TeamShare particles, pairs, awake;
  };
  std::unique_ptr<Shares> shares_;          // on the heap: a movable Executor keeps its address
  std::unique_ptr<TeamBarrier> barrier_;    // likewise
  std::unique_ptr<ThreadPool> pool_;        // likewise
  bool timing_ = false;
  TeamChoice choice_;
  TeamUse use_;
  struct Window {
    bool open = false, team = true, trial = false;
    std::uint64_t length = 0, steps = 0, left = 0;
    double work = 0.0, seconds = 0.0;
  };
  Window window_;
};

template <class F>
void Executor::run_team(F&& body) {
  auto job = [&](unsigned rank) { Team t(*this, rank, slots_.size()); body(t); };
  pool_->run(job);
}

}  // namespace polydem
