// The state of activity-aware stepping, private to System (activity.cpp,
// and the stages in step.cpp and contact_pass.cpp).
#pragma once

#include "polydem/simulation/system.hpp"

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace polydem {

struct System::Activity {
  // States of `awake`: kWaking is woken in this step, awake from the next.
  static constexpr std::uint8_t kAsleep = 0, kAwake = 1, kWaking = 2;
  static constexpr std::uint32_t kNobody = 0xffffffffu;  // a wake-up by no particle (a timer or a list build)

  // Per particle slot.
  std::vector<std::uint8_t> awake;       // kAsleep, kAwake or kWaking
  std::vector<std::uint8_t> touching;    // awake: touched something in this step's force pass
  std::vector<std::uint8_t> free;        // awake: no contact, no force and at rest after this step's correction
  std::vector<double> ref_x, ref_y, ref_angle, ref_t;  // sleepers: where they were at ref_t [m, rad, s]
  std::vector<std::int32_t> ref_ix, ref_iy;            // ... and their image counts then
  std::vector<std::uint32_t> epoch;      // counts a particle's sleeps: older wake-ups are stale
  std::vector<double> wake_at;           // sleepers: the time of their live wake-up [s] (INFINITY: none)
  // Awake: its gaps to sleeping neighbours were checked at some time with
  // velocity (check_vx, check_vy, check_omega); drift integrates how far its
  // points may since have run ahead of motion at that velocity [m], and
  // the check holds until next_check [s] while drift <= drift_allow [m].
  // sleeper_bound [s] is the exact earliest wake-up while drift is 0.
  std::vector<double> next_check, sleeper_bound, drift, drift_allow, check_vx, check_vy, check_omega;
  // The awake slots, ascending (the integrator's and the force pass's order).
  std::vector<std::uint32_t> active;
  // The pair list by particle (CSR): adj[adj_start[i] .. adj_start[i+1]) are
  // the indices of the listed pairs that hold i. The list is sorted by
  // (i, j), so the pairs whose lower slot is i are the run
  // [own_start[i], own_start[i+1]) of the list itself.
  std::vector<std::uint32_t> adj_start, adj, own_start;
  // Wake-ups of sleepers, a binary min-heap on (time, slot).
  struct Wake {
    double time;  // [s]: wake at the start of the step that ends at or after it
    std::uint32_t slot, epoch;
  };
  std::vector<Wake> heap;
  double list_expiry = 0.0;  // [s]: a sleeper may have moved skin/2 since the build by then
  double build_expiry = 0.0;  // [s]: list_expiry as the build left it (over all processes)
  std::vector<std::uint32_t> woken, staying;  // scratch
  // The schedule's decisions, applied once all are taken (scratch): a
  // sleeper woken by an awake neighbour's check, and a particle falling
  // asleep with its earliest wake-up [s].
  struct WakeBy {
    std::uint32_t slot, by;
  };
  struct Sleep {
    std::uint32_t slot;
    double earliest;
  };
  std::vector<WakeBy> wakes;
  std::vector<Sleep> slept;
  // Spread over processes: the ghosts' slots (ascending), and the ghosts
  // whose flag a refresh changed with their flag before it.
  std::vector<std::uint32_t> ghosts;
  std::vector<std::pair<std::uint32_t, std::uint8_t>> flips;
  bool ready = false;  // sized and set (activity_prepare() or a checkpoint)
  // Spread over processes: the slots whose record changed since the last
  // refresh other than by stepping (woken, fallen asleep), whether the next
  // refresh sends the awake too (after a step's correction) and whether it
  // sends every record (after a list build, which moves every wake-up).
  std::vector<std::uint8_t> changed;
  bool refresh_awake = true, refresh_all = true;
  std::vector<std::uint32_t> awake_near;      // scratch: awake neighbours of a particle falling asleep
  std::vector<PairGap> gaps;                  // scratch: gaps of an awake particle to its sleepers
  ActivityStats stats;

  // The per-particle reals, for sizing.
  std::array<std::vector<double>*, 11> reals() {
    return {&ref_x, &ref_y, &ref_angle, &ref_t, &next_check, &sleeper_bound, &drift, &drift_allow, &check_vx,
            &check_vy, &check_omega};
  }
  /// Every per-slot array of the stepper, once, as SystemState's list:
  /// f(array, kept) in the order of the checkpoints; the permutation of a
  /// reordering and the checkpoints both go through it.
  template <class F>
  void for_each_slot_array(F&& f) {
    using Kept = SystemState::Kept;
    f(awake, Kept::saved);
    for (std::vector<double>* v : reals()) f(*v, Kept::saved);
    f(ref_ix, Kept::saved);
    f(ref_iy, Kept::saved);
    f(epoch, Kept::saved);
    f(touching, Kept::derived);  // set again in every step
    f(free, Kept::derived);
    f(wake_at, Kept::derived);   // from the wake-ups a checkpoint saves
    f(changed, Kept::derived);
  }

  static bool later(const Wake& a, const Wake& b) { return a.time != b.time ? a.time > b.time : a.slot > b.slot; }
};

}  // namespace polydem
