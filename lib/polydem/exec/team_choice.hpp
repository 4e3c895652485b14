// TeamChoice: whether the next stretch of steps goes to the team of threads
// or to one thread, from how fast each has just been.
//
// On a shared host a team of two is not always faster than one thread (the
// cores' speeds and how well they pair drift with the other tenants; the
// measurements are in docs/PERFORMANCE.md). Both ways give the same bits, so the choice can follow the clock: the faster of the
// two latest measurements wins, and a window now and then goes to the other
// one so that a change of the host is noticed: after probe_every windows at
// first, and twice as many after each probe that finds the other still
// slower (up to 64 times as many; a probe that wins starts the count
// again), so that a mode much slower than the other (a team whose second
// core is busy with another job) costs little. One thread is measured
// first (it never waits for a core it lacks), then the team. Those first
// measurements and the probes are trials: the Executor gives them shorter
// windows and ends one early once it runs at less than half the other's
// rate, or after a quarter of its steps at less than 0.9 of it (losing()
// says so), so that a team that lacks a core costs a few of its slow
// steps, not a window of them. Results never depend on it;
// only the time does.
#pragma once

#include <algorithm>

namespace polydem {

/// Chooses, window by window, between a team and one thread (above).
class TeamChoice {
 public:
  /// probe_every: the mode not chosen runs one window after this many
  /// (at first); 0: always the team; 1: the two alternate (for tests).
  explicit TeamChoice(int probe_every = 0) : probe_every_(probe_every), gap_(probe_every), until_probe_(probe_every) {}

  /// The mode of the next window: true for the team.
  bool team() {
    bool pick = true;
    probing_ = trial_ = false;
    if (probe_every_ == 1) {
      pick = !last_;
    } else if (probe_every_ > 1) {
      if (!(rate_[0] > 0.0) || !(rate_[1] > 0.0)) {  // each measured once first, one thread first
        pick = rate_[0] > 0.0;
        trial_ = true;
      } else {
        pick = best();
        if (--until_probe_ <= 0) {
          pick = !pick;
          probing_ = trial_ = true;
        }
      }
    }
    return last_ = pick;
  }
  /// A window's work (steps, or awake particle-steps) and its wall time [s]
  /// (ignored unless both are positive and finite), for the mode team()
  /// returned last.
  void record(bool team, double work, double seconds) {
    if (work > 0.0 && seconds > 0.0 && work < 1e300 && seconds < 1e300) rate_[team ? 1 : 0] = work / seconds;
    if (probing_) {  // the probe lost (the other is still the faster): wait longer for the next one
      gap_ = best() != team ? std::min(2 * gap_, 64 * probe_every_) : probe_every_;
      until_probe_ = gap_;
      probing_ = false;
    }
  }
  /// Whether the window team() chose last is a trial: a mode's first
  /// measurement or a probe of the mode not chosen.
  bool trial() const { return trial_; }
  /// Whether a trial's window that has done `work` in `seconds` so far
  /// runs at less than `margin` times the other mode's latest rate (so
  /// that its end would most likely confirm the other mode).
  bool losing(bool team, double work, double seconds, double margin) const {
    const double other = rate_[team ? 0 : 1];
    return trial_ && other > 0.0 && seconds > 0.0 && work < margin * other * seconds;
  }
  /// The latest rates [work per s] of one thread and of the team (0: not measured).
  double rate(bool team) const { return rate_[team ? 1 : 0]; }

 private:
  bool best() const { return rate_[1] >= rate_[0]; }
  int probe_every_;
  int gap_, until_probe_;  // windows between probes now, and until the next one
  bool last_ = false, probing_ = false, trial_ = false;
  double rate_[2] = {0.0, 0.0};  // one thread, the team
};

}  // namespace polydem
