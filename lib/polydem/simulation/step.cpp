// The step, top to bottom: prepare() once, then step() and run(), which
// take the stages in this order for both steppers (brute force, and
// activity-aware with its wake-ups before and its schedule after):
//   1. predict     the integrator, for the stepper's particles
//   2. wrap        periodic images, forces cleared, move bounds
//   3. neighbours  the pair list rebuilt when a particle may have moved skin/2
//   4. contacts    narrow phase and laws for the stepper's pairs (contact_pass.cpp)
//   5. apply       the touching pairs' forces summed into their particles
//   6. correct     the integrator, from those forces
//   7. guards      finite state, overlap depth, energy (guards.cpp)
// The executor runs stages 1-6 on a team of threads or on this thread; the
// results do not depend on which.
#include "polydem/simulation/system.hpp"

#include "polydem/core/clock.hpp"
#include "polydem/core/error.hpp"
#include "polydem/exec/wait_slice.hpp"
#include "polydem/simulation/activity_state.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace polydem {

void System::prepare() {
  if (s_.stale) materialize();
  executor_.warm_up();
  const double rmax = largest_bounding_radius();
  if (act_ && s_.pairs.builds() == 0) s_.pairs = PairList(activity_list_skin());
  s_.params.box.require_minimum_image(2.0 * rmax + s_.pairs.skin());
  const StepAdvice a = step_advice();
  if (!s_.params.allow_unstable_dt && s_.params.dt > a.limit_dt) {
    std::ostringstream m;
    m << "dt = " << s_.params.dt << " s exceeds the stability limit " << a.limit_dt << " s for the stiffest contact ("
      << a.stiffest << ", k = " << a.stiffness << " N/m, m_eff = " << a.effective_mass
      << " kg, collision time " << a.collision_time << " s); use dt <= " << a.limit_dt << " s (advised "
      << a.recommended_dt << " s; a program may set SystemParams::allow_unstable_dt to run it anyway)";
    throw InvalidArgument(m.str());
  }
  integrator_->reset(s_.p);
  if (reorder_due()) reorder();
  s_.xf.resize(s_.p.size());
  s_.xf_stamp.assign(s_.p.size(), 0);
  // Forces at the starting positions: Verlet's first kick and Gear's second
  // derivative need them. Springs are restored afterwards so that this extra
  // pass does not advance them.
  reset_move_bounds();
  double worst = 0.0;  // spread over processes, all must take the same decision
  if (s_.pairs.tracks(s_.p.size()))
    for (std::size_t i = 0; i < s_.p.size(); ++i) worst = std::max(worst, s_.pairs.moved_squared(s_.params.box, i, s_.p.x[i], s_.p.y[i]));
  if (!s_.pairs.tracks(s_.p.size()) || s_.pairs.moved_beyond_skin(owned_max(worst))) build_pairs();
  std::vector<double> springs;
  for (const CandidatePair& c : s_.pairs.pairs()) springs.push_back(c.spring);
  const auto wall_springs = s_.wall_spring;
  ++s_.xf_epoch;  // transforms are computed on first use in a force pass
  std::fill(s_.p.fx.begin(), s_.p.fx.end(), 0.0);
  std::fill(s_.p.fy.begin(), s_.p.fy.end(), 0.0);
  std::fill(s_.p.torque.begin(), s_.p.torque.end(), 0.0);
  // Every listed pair, whatever the stepper (nobody is asleep yet).
  executor_.run_serial([&](Team& team) { compute_forces(team, false); });
  for (std::size_t k = 0; k < springs.size(); ++k) s_.pairs.pairs()[k].spring = springs[k];
  // A restored spring on a pair certified apart would outlive the pair's
  // next pass (a passed-over pair keeps its spring): no certificates yet.
  drop_certificates();
  s_.wall_spring = wall_springs;
  integrator_->initialize(s_.p, s_.params.dt, s_.params.rotation);
  if (halo_) halo_->refresh(*this);  // the ghosts' forces and history are their owners'
  // The energy guard's first reference is the start, so that a blow-up
  // before the first periodic check is caught too.
  s_.guard_energy = translational_energy() + rotational_energy() + owned_sum(s_.stats.elastic_bound);
  s_.guard_time = s_.time;
  if (act_) activity_prepare();
  s_.prepared = true;
}

void System::prepare_forces() {
  if (!s_.prepared) prepare();
}

void System::step() {
  if (!s_.prepared) prepare();
  else if (reorder_due()) reorder();
  if (act_) {
    activity_step();
  } else {
    // Stages 1-5 on a team (threads > 1: the team splits the particles and
    // the pairs) or on this thread; the guards, which may throw, run after.
    integrator_->prepare_step(s_.p, s_.params.dt, false);
    if (team_pays()) executor_.run_team([&](Team& team) { stages(team, s_.time + s_.params.dt); });
    else executor_.run_serial([&](Team& team) { stages(team, s_.time + s_.params.dt); });
    if (halo_) halo_->refresh(*this);  // the ghosts as their owners corrected them
  }
  s_.time += s_.params.dt;
  ++s_.steps;
  after_step();
}

// Stages 1-6 of one step on the calling thread of the team (or the only
// thread). The stepper decides which particles and pairs each stage sees:
// brute force, this thread's run of blocks of all particles and its share
// of the pair list; activity-aware, its slice of the awake list and those
// particles' pairs with other awake ones. Each thread keeps the same
// particles from predict to correct, so only two waits are needed: after
// the move bounds (every thread needs every predicted position and the
// same decision to rebuild the list) and after the contacts (every thread
// needs every touching pair).
// Returns false, with nothing changed past stage 2, when a thread of a
// brute-force team found the state the previous step left not finite
// (team_steps(): TeamSlot::first_bad, seen at the first wait).
bool System::stages(Team& team, double t1) {
  const double dt = s_.params.dt;
  const bool rotation = s_.params.rotation;
  team.mark();
  Selection mine = act_ ? awake_slice(team) : own_run(team);
  // Read before the first wait: once past it, one thread may already be
  // rebuilding (which moves the expiry), and all must take the same decision.
  bool expired = act_ && t1 >= act_->list_expiry;
  // 1. predict
  integrator_->predict(s_.p, mine, dt, rotation);
  // 2. wrap, clear the forces, and bound the moves since the list was built
  const double moved = mine.listed ? wrap_list(team, mine) : wrap_run(team, mine);
  team.charge_particles();
  // 3. neighbours: every thread (and, spread over processes, every
  // process) has the same largest move, so all or none enter
  double worst = team.max(moved);
  if (halo_) {
    // A list expired on any process (a sleeper there may have moved
    // skin/2) counts as a move past the skin on all.
    team.once([&] { halo_worst_ = halo_->max(expired ? INFINITY : worst); });
    worst = halo_worst_;
    expired = expired || worst == INFINITY;
  }
  for (std::size_t u = 0; u < team.size(); ++u)
    if (team_[u].first_bad != SIZE_MAX) return false;
  if (act_) {
    if (expired || s_.pairs.moved_beyond_skin(worst)) {
      team.once([&] { activity_rebuild(t1); });
      if (halo_) mine = awake_slice(team);  // the slots changed: particles came and went
    }
  } else if (!s_.pairs.tracks(s_.p.size()) || s_.pairs.moved_beyond_skin(worst)) {
    team.once([&] { build_pairs(); });
    if (halo_) mine = own_run(team);  // the slots changed: particles came and went
  }
  // 4-5. contacts and their forces applied (contact_pass.cpp)
  compute_forces(team, act_ != nullptr);
  // 6. correct
  integrator_->correct(s_.p, mine, dt, rotation);
  // 6a. activity-aware: each particle's own part of the schedule (activity.cpp)
  if (act_) settle(team, mine);
  return true;
}

// Brute force: this thread's run of whole blocks of the integrator (its
// share, TeamSlot::own_*), the slots whose forces it also sums.
Selection System::own_run(Team& team) {
  const auto [begin, end] = own_particles(team);
  return Selection::run(begin, end);
}

// Activity-aware: this thread's slice of the awake list.
Selection System::awake_slice(Team& team) {
  const auto [k0, k1] = team.slice(executor_.awake_share(), act_->active.size());
  return Selection::of(std::span<const std::uint32_t>(act_->active).subspan(k0, k1 - k0));
}

// Stage 2 for a run of slots; returns the run's largest squared move since
// the list was built [m^2].
double System::wrap_run(Team& team, const Selection& run) {
  const bool rotation = s_.params.rotation;
  const std::size_t n = s_.p.size(), begin = run.begin, end = run.end;
  const Box& box = s_.params.box;
  const bool periodic = box.is_periodic(), tracked = s_.pairs.tracks(n);
  double moved = 0.0;  // [m^2]
  // Raw pointers and the box's bounds in locals: the stores below could
  // otherwise alias them, and they would be reloaded for every particle.
  double *x = s_.p.x.data(), *y = s_.p.y.data(), *fx = s_.p.fx.data(), *fy = s_.p.fy.data(), *tq = s_.p.torque.data();
  double* bound = s_.moved.data();
  const double *angle = s_.p.angle.data(), *angle0 = s_.angle0.data(), *radius = s_.radius.data();
  const double *x0 = s_.pairs.build_x().data(), *y0 = s_.pairs.build_y().data();
  const double lx = box.lower.x(), ux = lx + box.size.x(), ly = box.lower.y(), uy = ly + box.size.y();
  const double sx = box.size.x(), sy = box.size.y();
  if (periodic)
    for (std::size_t i = begin; i < end; ++i)
      if (!(x[i] >= lx && x[i] < ux && y[i] >= ly && y[i] < uy)) box.wrap_outside(x[i], y[i], s_.p.image_x[i], s_.p.image_y[i]);
  for (std::size_t i = begin; i < end; ++i) {
    fx[i] = 0.0;
    fy[i] = 0.0;
  }
  if (rotation)
    for (std::size_t i = begin; i < end; ++i) tq[i] = 0.0;
  if (tracked) {
    // PairList::moved() without branches (vectorisable): between builds
    // a particle moves less than skin/2, so its nearest image differs
    // from its own by one side at most.
    const double hx = periodic ? 0.5 * sx : INFINITY, hy = periodic ? 0.5 * sy : INFINITY;
    for (std::size_t i = begin; i < end; ++i) {
      double dx = x[i] - x0[i], dy = y[i] - y0[i];
      dx -= std::abs(dx) > hx ? std::copysign(sx, dx) : 0.0;
      dy -= std::abs(dy) > hy ? std::copysign(sy, dy) : 0.0;
      moved = std::max(moved, dx * dx + dy * dy);
      bound[i] = SystemState::move_bound(dx, dy, radius[i], angle[i] - angle0[i]);
    }
  }
  // Transforms are computed on first use in this step's force pass (by the
  // threads owning the particles; stale from here, before the wait).
  if (team.rank() == 0) ++s_.xf_epoch;
  return moved;
}

// Stage 2 for a list of slots (the awake particles); a team in a walled box
// computes the transforms here, since its force pass cannot fill the lazy
// cache.
double System::wrap_list(Team& team, const Selection& list) {
  Activity& a = *act_;
  const Box& box = s_.params.box;
  // Walled boxes: every thread reads every particle's transform in the
  // force pass (contacts()); elsewhere each thread caches only its own
  // particles' there, lazily (owned_contacts()).
  const bool periodic = box.is_periodic(), cache = team.size() > 1 && box.kind == BoundaryKind::walls;
  double moved = 0.0;  // [m^2]
  for (const std::uint32_t i : list.list) {
    if (periodic) box.wrap(s_.p.x[i], s_.p.y[i], s_.p.image_x[i], s_.p.image_y[i]);
    s_.p.fx[i] = 0.0;
    s_.p.fy[i] = 0.0;
    s_.p.torque[i] = 0.0;
    a.touching[i] = 0;
    if (cache) {
      s_.xf[i] = Transform(Vec2(s_.p.x[i], s_.p.y[i]), Rot::from_angle(s_.p.angle[i]));
      s_.xf_stamp[i] = s_.xf_epoch;
    }
    const Vec2 m = s_.pairs.moved(box, i, s_.p.x[i], s_.p.y[i]);
    moved = std::max(moved, m.squaredNorm());
    s_.moved[i] = s_.move_bound(i, m);
  }
  return moved;
}

bool System::team_pays() const {
  return s_.params.threads.count > 1 && s_.p.size() >= s_.params.threads.min_particles;
}

// Brute force with a team: many steps in one parallel region, so that the
// team is not started and stopped at every step, and two barriers a step:
// one thread's correct of a step runs on into its predict and particle
// loop of the next (its own blocks), so the end of a step needs no
// barrier of its own. Every thread takes the same decision to go on or to
// leave the region from the same data: after a step's pair loop, the
// counts (n steps, the energy check or a reorder due) and the deepest
// overlap of the pass (which every thread reads from all the touches);
// at the next step's first barrier, whether the state the step left is
// finite (each thread sums its own particles' state after correct, a NaN
// or an infinity survives the sum, and notes its first non-finite slot
// before it predicts on). The serial after_step() then runs for the last
// step taken: the guards that tripped, the energy check, a reorder.
// A non-finite state is reported from the slot noted (the state itself
// has been predicted on), as check_finite() would have found it.
// Returns the steps taken; the last of them has not been through
// after_step().
std::uint64_t System::team_steps(std::uint64_t n) {
  integrator_->prepare_step(s_.p, s_.params.dt, false);
  const double dt = s_.params.dt, limit = s_.params.guards.max_overlap_fraction;
  const auto interval = static_cast<std::uint64_t>(s_.params.guards.interval);
  const std::uint64_t first = s_.steps;
  std::uint64_t taken = 0;
  std::size_t bad = SIZE_MAX;  // the first non-finite slot found at a step's first barrier
  // The shares follow the threads' speeds, measured over `balance` steps at
  // a time (the measurements restart with each region).
  const auto balance = static_cast<std::uint64_t>(s_.params.threads.balance_every);
  executor_.set_timing(balance > 0);
  for (TeamSlot& t : team_) t.first_bad = SIZE_MAX;  // after_step() has checked the state the region starts from
  const double start = s_.time;
  executor_.run_team([&](Team& tm) {
    const std::size_t me = tm.rank();
    const std::size_t team = tm.size();
    TeamSlot& t = team_[me];
    double now = start;  // each thread's copy of the clock (thread 0 moves time)
    for (std::uint64_t k = 1;; ++k, now += dt) {
      if (!stages(tm, now + dt)) {  // the state step k - 1 left is not finite
        if (me == 0) {
          taken = k - 1;
          for (std::size_t u = 0; u < team && bad == SIZE_MAX; ++u) bad = team_[u].first_bad;  // runs ascend
        }
        break;
      }
      double sum = 0.0;
      for (std::size_t i = t.own_begin; i < t.own_end; ++i)
        sum += finiteness_term(s_.p, i);
      if (!std::isfinite(sum)) {  // a finite state whose sum overflows goes on, as in check_finite()
        const std::size_t i = first_non_finite(t.own_begin, t.own_end);
        t.first_bad = i < t.own_end ? i : SIZE_MAX;
      }
      if (me == 0) {
        s_.time += dt;
        ++s_.steps;
      }
      tm.charge_particles();  // since the pair loop's barrier: sums and correct
      const bool leave = k == n || (limit > 0.0 && t.deepest > limit) || (interval > 0 && (first + k) % interval == 0) ||
                         reorder_due();
      if (leave) {
        if (me == 0) taken = k;
        break;
      }
      if (executor_.timing() && k % balance == 0) {
        tm.barrier();  // every thread is done with this step's shares
        // Without walls each thread takes its own particles' pairs (owned_contacts()).
        tm.once([&] { executor_.rebalance(s_.params.box.kind != BoundaryKind::walls); });
      }
    }
  });
  executor_.set_timing(false);
  for (TeamSlot& t : team_) t.first_bad = SIZE_MAX;
  if (bad != SIZE_MAX) throw_non_finite(bad);
  return taken;
}

// Brute force on one thread, at most n steps: the serial step() without
// its team, stopping before a reorder (run()'s loop does it).
std::uint64_t System::one_thread_steps(std::uint64_t n) {
  std::uint64_t taken = 0;
  while (taken < n) {
    integrator_->prepare_step(s_.p, s_.params.dt, false);
    executor_.run_serial([&](Team& team) { stages(team, s_.time + s_.params.dt); });
    s_.time += s_.params.dt;
    ++s_.steps;
    ++taken;
    after_step();
    if (reorder_due()) break;
  }
  return taken;
}

void System::run(std::uint64_t n) {
  // With a team, the calling thread waits for its workers at every step:
  // woken, it should run at once (exec/wait_slice.hpp).
  const exec::WaitSlice slice(executor_.threads() > 1 ? exec::WaitSlice::kTeamUs : 0.0);
  if (!act_ && team_pays() && !halo_) {
    // Windows of threads.window steps, each to the team or to one thread
    // (TeamChoice: whichever was faster lately); the same bits either way.
    for (std::uint64_t k = 0; k < n;) {
      if (!s_.prepared) prepare();
      else if (reorder_due()) reorder();
      const bool team = executor_.window_team(static_cast<std::uint64_t>(s_.params.threads.window));
      const std::uint64_t want = std::min(n - k, executor_.window_chunk());
      const double start = seconds_now();
      std::uint64_t taken = 0;
      if (team) {
        taken = team_steps(want);
        after_step();
      } else {
        taken = one_thread_steps(want);
      }
      executor_.window_add(taken, static_cast<double>(taken), seconds_now() - start);
      k += taken;
      // A window cut short (the run's end, a guard, a reorder) is recorded
      // only if it took enough of its steps to measure its mode.
      if (taken < want || k == n) executor_.window_close();
    }
    return;
  }
  for (std::uint64_t k = 0; k < n;) {
    if (act_ && s_.prepared && (halo_ || act_->active.empty())) {
      // Nobody awake: nothing happens until the next wake-up or list
      // expiry, so the clock ticks on alone (exactly as the steps would).
      // Spread over processes, all must be idle and tick to the same time.
      double next = std::min(act_->heap.empty() ? INFINITY : act_->heap.front().time, act_->list_expiry);
      if (halo_) {
        const double v = halo_->max(act_->active.empty() ? -next : INFINITY);
        next = v == INFINITY ? -INFINITY : -v;
      }
      const double dt = s_.params.dt;
      std::uint64_t skipped = 0;
      if (s_.time + dt < next) s_.stats = no_contacts();
      while (k < n && s_.time + dt < next) {
        s_.time += dt;
        ++s_.steps;
        ++k;
        ++skipped;
        if (s_.params.guards.interval > 0 && s_.steps % static_cast<std::uint64_t>(s_.params.guards.interval) == 0)
          check_energy();
      }
      if (skipped > 0) {
        act_->stats.skipped_steps += skipped;
        s_.stale = true;
        continue;
      }
    }
    step();
    ++k;
  }
}

void System::activity_step() {
  Activity& a = *act_;
  const double dt = s_.params.dt, t0 = s_.time, t1 = s_.time + dt;
  // 0. wake the sleepers due in this step
  while (!a.heap.empty() && a.heap.front().time <= t1) {
    std::pop_heap(a.heap.begin(), a.heap.end(), Activity::later);
    const Activity::Wake w = a.heap.back();
    a.heap.pop_back();
    if (a.awake[w.slot] == Activity::kAsleep && a.epoch[w.slot] == w.epoch) activity_wake(w.slot, t0, Activity::kNobody);
  }
  // Spread over processes: the ghosts due, as their owners wake them (the
  // wake-ups live there; each ghost carries its time).
  for (const std::uint32_t g : a.ghosts)
    if (a.awake[g] == Activity::kAsleep && a.wake_at[g] <= t1) activity_wake(g, t0, Activity::kNobody);
  activity_merge_woken();
  a.stats.awake_steps += static_cast<double>(owned_awake());  // the cost counts this process's particles
  // Stages 1-5 with a team when enough particles are awake to pay for it
  // (the team shares out the awake particles and their pairs; the results
  // do not depend on it), serially otherwise.
  ++s_.xf_epoch;  // transforms are computed on first use in this step (with a team: all, in stage 2)
  // A step that a team could take goes to it or to one thread, window by
  // window (TeamChoice: whichever was faster lately per awake particle).
  const bool eligible = s_.params.threads.count > 1 && a.active.size() >= s_.params.threads.min_awake;
  const bool team = eligible && executor_.window_team(static_cast<std::uint64_t>(s_.params.threads.window));
  for (TeamSlot& t : team_) t.finite = true;  // a thread without a run of the awake list has nothing to report
  const double start = eligible ? seconds_now() : 0.0;
  const double awake = static_cast<double>(a.active.size());
  // One thread's steps stay off the pool: starting its team costs every
  // step a hand-over to the workers (a dilute gas's whole step is 2 us).
  integrator_->prepare_step(s_.p, dt, true);
  if (team) {
    // The team's shares of the awake list follow the threads' measured
    // work (stages 1-2, the pair loop, and stages 5-6a from the wait after
    // it), every threads.balance_every team steps.
    const auto balance = static_cast<std::uint64_t>(s_.params.threads.balance_every);
    if (balance > 0 && !executor_.timing()) executor_.set_timing(true);
    executor_.run_team([&](Team& tm) {
      stages(tm, t1);
      tm.charge_particles();
    });
    if (balance > 0 && (executor_.use().team + 1) % balance == 0) executor_.rebalance_awake();  // window_add() counts it below
  } else {
    executor_.run_serial([&](Team& tm) { stages(tm, t1); });
  }
  if (halo_) halo_refresh();  // the ghosts as their owners corrected them
  // 6. schedule: checks, wake-ups, sleep
  activity_schedule(t1);
  activity_merge_woken();
  if (eligible) executor_.window_add(1, awake, seconds_now() - start);
  a.stats.awake = owned_awake();
  s_.stale = a.active.size() < s_.p.size();
}

}  // namespace polydem
