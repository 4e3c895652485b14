#include "polydem/exec/executor.hpp"

#include "polydem/core/clock.hpp"

#include <algorithm>

namespace polydem {

namespace {
// A waiter's polls before it sleeps: while the team has a core per
// thread, TeamBarrier's (about a step's serial part); a handful when it
// outnumbers the cores (a polling waiter would keep a descheduled thread
// of its own team off the core).
unsigned polls_for(int threads) {
  return static_cast<unsigned>(threads) <= usable_cores() ? TeamBarrier::kPolls : 16u;
}
}  // namespace

Executor::Executor(int threads, int probe_every)
    : threads_(threads),
      slots_(static_cast<std::size_t>(threads)),
      shares_(std::make_unique<Shares>()),
      barrier_(std::make_unique<TeamBarrier>(polls_for(threads))),
      pool_(std::make_unique<ThreadPool>(static_cast<unsigned>(threads), polls_for(threads))),
      choice_(probe_every) {
  shares_->particles.reset(slots_.size());
  shares_->pairs.reset(slots_.size());
  shares_->awake.reset(slots_.size());
}

void Executor::warm_up() { pool_->start(); }

void Executor::barrier(std::size_t team) {
  if (team > 1) barrier_->wait(static_cast<unsigned>(team));
}

void Executor::set_timing(bool on) {
  timing_ = on;
  for (Slot& s : slots_) s.particle_busy = s.pair_busy = 0.0;
}

void Executor::rebalance(bool pairs_follow) {
  if (pairs_follow) {
    shares_->particles.rebalance(take_busy(true, true));
    return;
  }
  // Each share by its own work.
  shares_->particles.rebalance(take_busy(true, false));
  shares_->pairs.rebalance(take_busy(false, true));
}

void Executor::rebalance_awake() { shares_->awake.rebalance(take_busy(true, true)); }

std::vector<double> Executor::take_busy(bool particles, bool pairs) {
  std::vector<double> busy(slots_.size(), 0.0);
  for (std::size_t u = 0; u < slots_.size(); ++u) {
    if (particles) busy[u] += std::exchange(slots_[u].particle_busy, 0.0);
    if (pairs) busy[u] += std::exchange(slots_[u].pair_busy, 0.0);
  }
  return busy;
}

bool Executor::window_team(std::uint64_t length) {
  if (!window_.open) {
    const bool team = choice_.team();
    const bool trial = choice_.trial();
    const std::uint64_t steps = trial ? std::max<std::uint64_t>(length / 4, kTrialChunk) : std::max<std::uint64_t>(length, 1);
    window_ = Window{true, team, trial, steps, 0, steps, 0.0, 0.0};
  }
  return window_.team;
}

std::uint64_t Executor::window_chunk() const {
  if (!window_.open) return 1;
  return window_.trial ? std::min(window_.left, kTrialChunk) : window_.left;
}

void Executor::window_add(std::uint64_t steps, double work, double seconds) {
  (window_.team ? use_.team : use_.one_thread) += steps;
  window_.work += work;
  window_.seconds += seconds;
  window_.steps += steps;
  window_.left -= std::min(window_.left, steps);
  // A trial behind by half after its first chunk, or by a tenth after a
  // quarter of its steps, has seen enough.
  const double margin = 4 * window_.steps >= window_.length ? 0.9 : 0.5;
  if (window_.left == 0 || (window_.trial && window_.steps >= kTrialChunk &&
                            choice_.losing(window_.team, window_.work, window_.seconds, margin))) {
    choice_.record(window_.team, window_.work, window_.seconds);
    window_.open = false;
  }
}

void Executor::window_close() {
  if (window_.open && 2 * window_.steps >= std::min<std::uint64_t>(window_.length, 64))
    choice_.record(window_.team, window_.work, window_.seconds);
  window_.open = false;
}

void Team::barrier() { exec_->barrier(size_); }

std::pair<std::size_t, std::size_t> Team::slice(std::size_t count) const {
  // Equal slices, the first count % size one item longer (OpenMP's static schedule).
  const std::size_t q = count / size_, r = count % size_;
  const std::size_t first = rank_ * q + std::min(rank_, r);
  return {first, first + q + (rank_ < r ? 1 : 0)};
}

double Team::max(double mine) {
  if (size_ == 1) return mine;
  exec_->slots_[rank_].value = mine;
  barrier();
  double worst = 0.0;
  for (std::size_t t = 0; t < size_; ++t) worst = std::max(worst, exec_->slots_[t].value);
  return worst;
}

// A team of one has no shares to balance: its clocks stay off.
void Team::mark() {
  if (exec_->timing_ && size_ > 1) exec_->slots_[rank_].mark = seconds_now();
}

void Team::charge_particles() {
  if (!exec_->timing_ || size_ == 1) return;
  Executor::Slot& s = exec_->slots_[rank_];
  s.particle_busy += seconds_now() - s.mark;
}

void Team::charge_pairs() {
  if (!exec_->timing_ || size_ == 1) return;
  Executor::Slot& s = exec_->slots_[rank_];
  s.pair_busy += seconds_now() - s.mark;
}

}  // namespace polydem
