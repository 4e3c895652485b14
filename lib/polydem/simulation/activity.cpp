// Activity-aware stepping: a dilute gas spends most of its time in free
// flight, which is exact (x + v t, angle + omega t), so only particles in or
// near contact go through the integrator and the force pass.
//
// Every particle is awake or asleep. A sleeper is stored as its state at the
// time it fell asleep and is advanced on demand (particles(), a wake-up, a
// list build): nothing is spent on it in between. It is woken before any
// contact can begin, from two bounds:
//   gap    separation_bound (a separating-axis lower bound on the distance),
//   speed  |v_j - v_i| + |omega_i| R_i + |omega_j| R_j (R: bounding radius),
//          which no point of j approaches any point of i faster than,
// so that no contact of the pair begins before t + gap / speed, as long as
// neither velocity changes. Two sleepers' velocities do not change: the
// pair's wake-up goes on a heap at that time minus wake_margin_steps steps.
// An awake particle whose velocity changed in a step (a contact, or the
// integrator's history dying out after one) checks its gaps to its sleeping
// neighbours again after that step, and wakes those it may reach within the
// margin. An awake particle in free flight with no history falls asleep
// once no contact is possible within min_sleep_steps steps. These
// decisions are all taken from the state a step left and applied together
// (activity_schedule()), so that none depends on the order of the
// particles, nor, spread over processes, on which process holds them.
//
// The neighbours come from a Verlet list with a wide skin (activity_skin),
// rebuilt when an awake particle has moved skin/2 since the build or a
// sleeper may have (known in advance from its speed). With nobody awake,
// run() lets the clock tick to the next wake-up without any other work.
//
// The awake particles go through the same integrator arithmetic, pair
// force code and summation order as brute force; what differs is the free
// flight of sleepers (one product instead of a sum of steps, a round-off
// difference) and the order of pairs in no sum. A sleeper woken already
// touching would be a missed contact onset: it is counted (late_wakes), and
// the validation requires none.
#include "polydem/simulation/activity_state.hpp"

#include "polydem/core/binary_io.hpp"
#include "polydem/core/clock.hpp"
#include "polydem/core/permute.hpp"
#include "polydem/geometry/separation.hpp"

#include <algorithm>
#include <cstring>
#include <cmath>
#include <limits>
#include <numeric>

namespace polydem {

namespace {


void build_adjacency(const std::vector<CandidatePair>& list, std::size_t n, std::vector<std::uint32_t>& start,
                     std::vector<std::uint32_t>& adj, std::vector<std::uint32_t>& own) {
  start.assign(n + 1, 0);
  own.assign(n + 1, 0);
  for (const CandidatePair& c : list) {
    ++start[c.i + 1];
    ++start[c.j + 1];
    ++own[c.i + 1];
  }
  for (std::size_t k = 1; k <= n; ++k) {
    start[k] += start[k - 1];
    own[k] += own[k - 1];
  }
  adj.resize(2 * list.size());
  std::vector<std::uint32_t> at(start.begin(), start.end() - 1);
  for (std::uint32_t k = 0; k < list.size(); ++k) {
    adj[at[list[k].i]++] = k;
    adj[at[list[k].j]++] = k;
  }
}
}  // namespace

void System::activity_prepare() {
  Activity& a = *act_;
  const std::size_t n = s_.p.size();
  a.awake.assign(n, Activity::kAwake);
  a.touching.assign(n, 0);
  a.free.assign(n, 0);
  for (std::vector<double>* v : a.reals()) v->assign(n, 0.0);
  a.next_check.assign(n, -INFINITY);  // every particle checks its neighbours after the first step
  a.ref_ix.assign(n, 0);
  a.ref_iy.assign(n, 0);
  a.epoch.assign(n, 0);
  a.wake_at.assign(n, INFINITY);
  a.changed.assign(n, 0);
  a.refresh_all = true;
  a.active.resize(n);
  std::iota(a.active.begin(), a.active.end(), 0u);
  a.heap.clear();
  a.list_expiry = a.build_expiry = INFINITY;
  build_adjacency(s_.pairs.pairs(), n, a.adj_start, a.adj, a.own_start);
  a.ghosts.clear();
  for (std::uint32_t i = 0; i < n; ++i)
    if (s_.ghost[i]) a.ghosts.push_back(i);
  a.stats.awake = n - a.ghosts.size();
  a.ready = true;
  s_.stale = false;
}

// Sleepers' entries in s_.p brought to time t (their reference is untouched,
// so looking never changes a trajectory).
void System::materialize_at(double t) const {
  for (std::uint32_t i = 0; i < s_.p.size(); ++i)
    if (act_->awake[i] == Activity::kAsleep) fly(i, t);
}

// Where particle k is at time t (awake: its present state; asleep: its
// free flight from its reference, not wrapped).
Pose System::pose_at(std::uint32_t k, double t) const {
  const Activity& a = *act_;
  if (a.awake[k] != Activity::kAsleep) return Pose(s_.p.x[k], s_.p.y[k], s_.p.angle[k]);
  const double s = t - a.ref_t[k];
  return Pose(a.ref_x[k] + s_.p.vx[k] * s, a.ref_y[k] + s_.p.vy[k] * s,
              s_.params.rotation ? a.ref_angle[k] + s_.p.omega[k] * s : a.ref_angle[k]);
}

// Sleeper i's free flight from its reference to time t, into s_.p (wrapped).
void System::fly(std::uint32_t i, double t) const {
  const Pose q = pose_at(i, t);
  s_.p.x[i] = q.position.x();
  s_.p.y[i] = q.position.y();
  s_.p.angle[i] = q.angle;
  s_.p.image_x[i] = act_->ref_ix[i];
  s_.p.image_y[i] = act_->ref_iy[i];
  if (s_.params.box.is_periodic()) s_.params.box.wrap(s_.p.x[i], s_.p.y[i], s_.p.image_x[i], s_.p.image_y[i]);
}

void System::materialize() const {
  if (act_ && act_->awake.size() == s_.p.size()) materialize_at(s_.time);
  s_.stale = false;
}

void System::activity_wake(std::uint32_t i, double t, std::uint32_t by) {
  Activity& a = *act_;
  fly(i, t);
  a.awake[i] = Activity::kWaking;
  a.touching[i] = 0;
  a.next_check[i] = -INFINITY;
  a.wake_at[i] = INFINITY;
  a.woken.push_back(i);
  a.changed[i] = 1;
  if (s_.ghost[i]) return;  // its owner counts it
  ++a.stats.wakes;
  if (by == Activity::kNobody) return;
  // Woken by an awake neighbour: already touching it would be a contact
  // whose onset the bounds missed.
  Vec2 d(s_.p.x[i] - s_.p.x[by], s_.p.y[i] - s_.p.y[by]);
  if (s_.params.box.is_periodic()) d = s_.params.box.minimum_image(d);
  const Transform xb(Vec2(s_.p.x[by], s_.p.y[by]), Rot::from_angle(s_.p.angle[by]));
  const Transform xi(xb.position + d, Rot::from_angle(s_.p.angle[i]));
  if (separation_bound(s_.shapes[s_.p.shape[by]], xb, s_.shapes[s_.p.shape[i]], xi) <= 0.0 &&
      collide(s_.shapes[s_.p.shape[by]], xb, s_.shapes[s_.p.shape[i]], xi, s_.params.tolerances, false).touching)
    ++a.stats.late_wakes;
}

void System::activity_sleep(std::uint32_t i, double t, double earliest) {
  Activity& a = *act_;
  a.awake[i] = Activity::kAsleep;
  a.ref_x[i] = s_.p.x[i];
  a.ref_y[i] = s_.p.y[i];
  a.ref_angle[i] = s_.p.angle[i];
  a.ref_t[i] = t;
  a.ref_ix[i] = s_.p.image_x[i];
  a.ref_iy[i] = s_.p.image_y[i];
  ++a.epoch[i];
  ++a.stats.sleeps;
  a.wake_at[i] = earliest;
  a.changed[i] = 1;
  if (std::isfinite(earliest)) {
    a.heap.push_back({earliest, i, a.epoch[i]});
    std::push_heap(a.heap.begin(), a.heap.end(), Activity::later);
  }
  // When it may have moved skin/2 from where the list was built.
  const double speed = std::hypot(s_.p.vx[i], s_.p.vy[i]);
  if (speed > 0.0) {
    const double left = 0.5 * s_.pairs.skin() - std::sqrt(s_.pairs.moved_squared(s_.params.box, i, s_.p.x[i], s_.p.y[i]));
    a.list_expiry = std::min(a.list_expiry, t + left / speed - 2.0 * s_.params.dt);
  }
}

// A lower bound on the distance of pair (i, j) at time t [m] (<= 0: they
// may touch) and on the speed at which it can close [m/s], while their
// velocities stay as they are.
System::PairGap System::pair_gap(std::uint32_t i, std::uint32_t j, double t) {
  const Activity& a = *act_;
  const Pose pi = pose_at(i, t), pj = pose_at(j, t);
  Vec2 d = pj.position - pi.position;
  if (s_.params.box.is_periodic()) d = s_.params.box.minimum_image(d);
  PairGap g;
  g.speed = std::hypot(s_.p.vx[j] - s_.p.vx[i], s_.p.vy[j] - s_.p.vy[i]);
  if (s_.params.rotation) g.speed += std::abs(s_.p.omega[i]) * s_.radius[i] + std::abs(s_.p.omega[j]) * s_.radius[j];
  // The bounding circles first: past the list's expiry the pair is looked
  // at again anyway, so a finer gap would buy nothing. (The expiry as the
  // build left it: the same on every process, whoever fell asleep since.)
  g.gap = d.norm() - s_.radius[i] - s_.radius[j];
  if (g.gap > 0.0 && (g.speed == 0.0 || t + g.gap / g.speed >= a.build_expiry)) return g;
  if (!s_.ghost[i]) ++act_->stats.bound_checks;
  const Transform ti(pi);
  const Transform tj(ti.position + d, Rot::from_angle(pj.angle));
  g.gap = separation_bound(s_.shapes[s_.p.shape[i]], ti, s_.shapes[s_.p.shape[j]], tj);
  return g;
}

// The earliest time [s] pair (i, j) can touch, from their states at t, if
// their velocities stay as they are; t when they may touch already.
double System::pair_contact_time(std::uint32_t i, std::uint32_t j, double t) {
  const PairGap g = pair_gap(i, j, t);
  if (g.gap <= 0.0) return t;
  return g.speed > 0.0 ? t + g.gap / g.speed : INFINITY;
}

// Awake particle i's gaps to its sleeping neighbours at time t: those it
// may reach within the margin are to be woken (Activity::wakes); the
// others hold until next_check, or until i's drift from its present
// velocity eats half the smallest gap.
void System::activity_check_sleepers(std::uint32_t i, double t) {
  Activity& a = *act_;
  const double margin = s_.params.activity.wake_margin_steps * s_.params.dt;
  const auto& list = s_.pairs.pairs();
  double smallest = INFINITY, exact = INFINITY;
  a.gaps.clear();
  for (std::uint32_t e = a.adj_start[i]; e < a.adj_start[i + 1]; ++e) {
    const CandidatePair& c = list[a.adj[e]];
    const std::uint32_t j = c.i == i ? c.j : c.i;
    if (a.awake[j] != Activity::kAsleep) continue;
    const PairGap g = pair_gap(i, j, t);
    if (g.gap <= g.speed * margin) {
      a.wakes.push_back({j, i});
      continue;
    }
    smallest = std::min(smallest, g.gap);
    if (g.speed > 0.0) {
      exact = std::min(exact, t + g.gap / g.speed - margin);
      a.gaps.push_back(g);
    }
  }
  const double allow = 0.5 * smallest;
  double next = INFINITY;
  for (const PairGap& g : a.gaps) next = std::min(next, t + (g.gap - allow) / g.speed - margin);
  a.next_check[i] = next;
  a.sleeper_bound[i] = exact;
  a.drift[i] = 0.0;
  a.drift_allow[i] = allow;
  a.check_vx[i] = s_.p.vx[i];
  a.check_vy[i] = s_.p.vy[i];
  a.check_omega[i] = s_.p.omega[i];
}

// The earliest time [s] particle i can reach a wall (bounding circle).
double System::wall_contact_time(std::uint32_t i, double t) const {
  if (s_.params.box.kind != BoundaryKind::walls) return INFINITY;
  const Vec2 c = pose_at(i, t).position;
  const double x = c.x(), y = c.y();
  const Box& b = s_.params.box;
  const double gap = std::min({x - b.lower.x(), b.lower.x() + b.size.x() - x, y - b.lower.y(), b.lower.y() + b.size.y() - y}) -
                     s_.radius[i];
  if (gap <= 0.0) return t;
  const double speed = std::hypot(s_.p.vx[i], s_.p.vy[i]);
  return speed > 0.0 ? t + gap / speed : INFINITY;
}

// A new list at time t: sleepers brought to t, their wake-ups recomputed.
void System::activity_rebuild(double t) {
  Activity& a = *act_;
  const double margin = s_.params.activity.wake_margin_steps * s_.params.dt;
  materialize_at(t);
  s_.stale = false;  // the sleepers are at t: the hand-over over processes reads them
  build_pairs();  // spread over processes, the slots change (activity_reslot())
  const std::size_t n = s_.p.size();
  build_adjacency(s_.pairs.pairs(), n, a.adj_start, a.adj, a.own_start);
  ++a.stats.rebuilds;
  a.refresh_all = true;  // the wake-ups below change on every process
  a.changed.assign(n, 0);
  a.heap.clear();
  a.list_expiry = INFINITY;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (a.awake[i] != Activity::kAsleep) {
      a.next_check[i] = -INFINITY;
      continue;
    }
    const double speed = std::hypot(s_.p.vx[i], s_.p.vy[i]);
    if (speed > 0.0) a.list_expiry = std::min(a.list_expiry, t + 0.5 * s_.pairs.skin() / speed - 2.0 * s_.params.dt);
  }
  if (halo_) a.list_expiry = -halo_->max(-a.list_expiry);  // every process's sleepers
  a.build_expiry = a.list_expiry;
  std::vector<double> earliest(n, INFINITY);
  for (const CandidatePair& c : s_.pairs.pairs()) {
    if (a.awake[c.i] != Activity::kAsleep || a.awake[c.j] != Activity::kAsleep) continue;
    const double tc = pair_contact_time(c.i, c.j, t) - margin;
    earliest[c.i] = std::min(earliest[c.i], tc);
    earliest[c.j] = std::min(earliest[c.j], tc);
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    // A ghost's pairs are not all here: its owner decides, and the
    // refresh after the step brings the decision.
    if (a.awake[i] != Activity::kAsleep || s_.ghost[i]) continue;
    const double e = std::min(earliest[i], wall_contact_time(i, t) - margin);
    a.wake_at[i] = INFINITY;
    if (e <= t) {
      activity_wake(i, t, Activity::kNobody);
    } else if (std::isfinite(e)) {
      ++a.epoch[i];
      a.heap.push_back({e, i, a.epoch[i]});
      a.wake_at[i] = e;
    }
  }
  std::make_heap(a.heap.begin(), a.heap.end(), Activity::later);
  s_.stale = false;
}

// After the correction at time t: who must be checked, woken or put to
// sleep. Every decision reads the flags as the step left them and is
// applied once all are taken, so that none depends on the order of the
// particles nor on which process holds them (spread over processes, each
// decides for its own particles, and for its own sleepers woken by any
// neighbour's check; the refresh then brings every ghost's outcome).
void System::activity_schedule(double t) {
  Activity& a = *act_;
  const double dt = s_.params.dt;
  const double margin = s_.params.activity.wake_margin_steps * dt, horizon = t + s_.params.activity.min_sleep_steps * dt;
  const auto& list = s_.pairs.pairs();
  a.staying.clear();
  a.wakes.clear();
  a.slept.clear();
  for (const std::uint32_t i : a.active) {
    const bool free = a.free[i];  // and drift[i] brought up to date: stage 6a (settle())
    const std::size_t first_wake = a.wakes.size();
    // A ghost checks too: its wake-ups of this process's sleepers are
    // exact (the pair is here); its own bounds are its owner's to keep.
    if (t >= a.next_check[i] || a.drift[i] > a.drift_allow[i] || (free && a.drift[i] > 0.0))
      activity_check_sleepers(i, t);
    if (free && !s_.ghost[i]) {
      // Asleep, it must be woken before any contact: with sleepers (the
      // exact bound of the check just made), walls and awake neighbours
      // (those its check wakes included). A neighbour awake now may fall
      // asleep in this schedule too, with no bound on their pair: its
      // contact time goes into the wake-up.
      double earliest = std::min(a.sleeper_bound[i], wall_contact_time(i, t) - margin);
      bool can_sleep = earliest >= horizon;
      for (std::uint32_t e = a.adj_start[i]; e < a.adj_start[i + 1] && can_sleep; ++e) {
        const CandidatePair& c = list[a.adj[e]];
        const std::uint32_t j = c.i == i ? c.j : c.i;
        bool near = a.awake[j] != Activity::kAsleep;
        for (std::size_t k = first_wake; k < a.wakes.size() && !near; ++k) near = a.wakes[k].slot == j;
        if (!near) continue;
        const double tc = pair_contact_time(i, j, t) - margin;
        can_sleep = tc >= horizon;
        earliest = std::min(earliest, tc);
      }
      if (can_sleep) {
        a.slept.push_back({i, earliest});
        continue;
      }
    }
    a.staying.push_back(i);
  }
  // Each sleeper woken once, by its first waker in slot order (the wakes
  // were found in that order); a ghost by its owner.
  std::stable_sort(a.wakes.begin(), a.wakes.end(),
                   [](const Activity::WakeBy& x, const Activity::WakeBy& y) { return x.slot < y.slot; });
  for (std::size_t k = 0; k < a.wakes.size(); ++k)
    if ((k == 0 || a.wakes[k].slot != a.wakes[k - 1].slot) && !s_.ghost[a.wakes[k].slot])
      activity_wake(a.wakes[k].slot, t, a.wakes[k].by);
  for (const Activity::Sleep& z : a.slept) activity_sleep(z.slot, t, z.earliest);
  a.active.swap(a.staying);
  if (halo_) {
    a.refresh_awake = false;  // those that only stepped were sent after the correction
    halo_refresh();  // the ghosts' outcomes, from their owners
    for (const auto& [g, before] : a.flips)
      if (a.awake[g] == Activity::kAsleep && before != Activity::kAsleep) a.slept.push_back({g, 0.0});
    activity_ghosts_changed();
  }
  // The awake neighbours of the particles that fell asleep check their gaps
  // to them after the next step.
  for (const Activity::Sleep& z : a.slept)
    for (std::uint32_t e = a.adj_start[z.slot]; e < a.adj_start[z.slot + 1]; ++e) {
      const CandidatePair& c = list[a.adj[e]];
      const std::uint32_t j = c.i == z.slot ? c.j : c.i;
      if (a.awake[j] != Activity::kAsleep) a.next_check[j] = -INFINITY;
    }
}

// Follows a reordering of the slots (new slot k holds old slot order[k];
// the particles, integrator and pair list are permuted already): the
// per-slot state moves with them, the awake list and the wake-ups are
// relabelled, and the adjacency is rebuilt from the permuted list.
void System::activity_permute(std::span<const std::uint32_t> order) {
  Activity& a = *act_;
  const std::size_t n = order.size();
  if (a.awake.size() != n) return;  // not prepared yet: activity_prepare() sizes it all
  const std::vector<std::uint32_t> slot = new_slots(order);
  a.for_each_slot_array([&](auto& v, SystemState::Kept) { permute_slots(v, order); });
  for (std::vector<std::uint32_t>* list : {&a.active, &a.woken}) {
    for (std::uint32_t& i : *list) i = slot[i];
    std::sort(list->begin(), list->end());
  }
  for (Activity::Wake& w : a.heap) w.slot = slot[w.slot];
  std::make_heap(a.heap.begin(), a.heap.end(), Activity::later);
  build_adjacency(s_.pairs.pairs(), n, a.adj_start, a.adj, a.own_start);
  a.ghosts.clear();
  for (std::uint32_t i = 0; i < n; ++i)
    if (s_.ghost[i]) a.ghosts.push_back(i);
}

// The pair list was put in place without a build: the adjacency anew.
void System::activity_relist() {
  Activity& a = *act_;
  build_adjacency(s_.pairs.pairs(), s_.p.size(), a.adj_start, a.adj, a.own_start);
}

// The particles woken in this step join the awake list (kept ascending).
void System::activity_merge_woken() {
  Activity& a = *act_;
  if (a.woken.empty()) return;
  std::sort(a.woken.begin(), a.woken.end());
  for (const std::uint32_t i : a.woken) a.awake[i] = Activity::kAwake;
  const std::size_t mid = a.active.size();
  a.active.insert(a.active.end(), a.woken.begin(), a.woken.end());
  std::inplace_merge(a.active.begin(), a.active.begin() + static_cast<std::ptrdiff_t>(mid), a.active.end());
  a.woken.clear();
}

// 6a. The schedule's part that is each particle's own (the rest of stage 6,
// activity_schedule(), goes in the awake list's order), for this thread's
// slice: whether it is free (no contact, no force, at rest), and how far
// its points may have run ahead of motion at its checked velocity; and the
// finiteness sum of the guard (check_finite()). A team does it for the
// particles each thread has just corrected: done serially after the team,
// it pulled every awake particle's state to the first thread at every
// step, and the other's next predict had to fetch its own particles back
// (that predict ran 2.3-3.6x slower than the first thread's).
void System::settle(Team& team, const Selection& mine) {
  Activity& a = *act_;
  const double dt = s_.params.dt;
  const bool rotation = s_.params.rotation;
  double sum = 0.0;  // the finiteness sum of the slice (check_finite())
  for (const std::uint32_t i : mine.list) {
    sum += finiteness_term(s_.p, i);
    a.free[i] = !a.touching[i] && s_.p.fx[i] == 0.0 && s_.p.fy[i] == 0.0 && s_.p.torque[i] == 0.0 && integrator_->at_rest(i);
    double deviation = std::hypot(s_.p.vx[i] - a.check_vx[i], s_.p.vy[i] - a.check_vy[i]);
    if (rotation) deviation += std::abs(s_.p.omega[i] - a.check_omega[i]) * s_.radius[i];
    a.drift[i] += deviation * dt;
  }
  team_[team.rank()].finite = std::isfinite(sum);
}

void System::activity_save(std::ostream& out) const {
  using namespace binary;
  const Activity& a = *act_;
  act_->for_each_slot_array([&](const auto& v, SystemState::Kept kept) {
    if (kept == SystemState::Kept::saved) put(out, v);
  });
  put(out, a.active);
  std::vector<double> wake_time;
  std::vector<std::uint32_t> wake_slot;
  for (const Activity::Wake& w : a.heap) {
    wake_time.push_back(w.time);
    wake_slot.push_back(w.slot);
    wake_slot.push_back(w.epoch);
  }
  put(out, wake_time);
  put(out, wake_slot);
  put(out, a.list_expiry);
  put(out, a.stats);
  put(out, a.build_expiry);
}

void System::activity_load(std::istream& in) {
  using namespace binary;
  Activity& a = *act_;
  const std::size_t n = s_.p.size();
  a.for_each_slot_array([&](auto& v, SystemState::Kept kept) {
    if (kept != SystemState::Kept::saved) return;
    get(in, v, n);
    if (v.size() != n) throw InvalidArgument("checkpoint: corrupted activity-aware stepping state");
  });
  get(in, a.active, n);
  std::vector<double> wake_time;
  std::vector<std::uint32_t> wake_slot;
  get(in, wake_time, std::uint64_t{1} << 32);
  get(in, wake_slot, std::uint64_t{1} << 33);
  get(in, a.list_expiry);
  get(in, a.stats);
  // Written before 2026-12-24, the state ends here (the end marker
  // follows), and the schedule it was stepped by is not today's.
  std::uint64_t raw = 0;
  get(in, raw);
  if (raw == 0x31455441'5453'4450ull)
    throw InvalidArgument("checkpoint: written by an older polydem, whose activity-aware stepping decided in another "
                          "order; resume it with the binary that wrote it, or start the run again");
  std::memcpy(&a.build_expiry, &raw, sizeof raw);
  bool ok = a.awake.size() == n && a.ref_ix.size() == n && a.ref_iy.size() == n && a.epoch.size() == n &&
            wake_slot.size() == 2 * wake_time.size();
  for (const std::uint32_t i : a.active) ok = ok && i < n && a.awake[i] == Activity::kAwake;
  a.heap.clear();
  for (std::size_t k = 0; ok && k < wake_time.size(); ++k) {
    ok = wake_slot[2 * k] < n;
    a.heap.push_back({wake_time[k], wake_slot[2 * k], wake_slot[2 * k + 1]});
  }
  if (!ok) throw InvalidArgument("checkpoint: corrupted activity-aware stepping state");
  a.touching.assign(n, 0);
  a.free.assign(n, 0);
  a.wake_at.assign(n, INFINITY);  // the live wake-ups' times
  a.changed.assign(n, 0);
  a.refresh_all = true;
  for (const Activity::Wake& w : a.heap)
    if (a.awake[w.slot] == Activity::kAsleep && a.epoch[w.slot] == w.epoch) a.wake_at[w.slot] = w.time;
  build_adjacency(s_.pairs.pairs(), n, a.adj_start, a.adj, a.own_start);
  a.ghosts.clear();
  for (std::uint32_t i = 0; i < n; ++i)
    if (s_.ghost[i]) a.ghosts.push_back(i);
  a.ready = true;
  s_.stale = true;
}

}  // namespace polydem
