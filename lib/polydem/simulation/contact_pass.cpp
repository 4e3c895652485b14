// Stages 4-5 of a step, the contacts: every pair (and wall) the stepper
// hands over goes through the narrow phase and the laws (contact_force(),
// written once), and the touching pairs' results are summed into their
// particles in the order of the pair list, whatever the thread count.
#include "polydem/simulation/system.hpp"

#include "polydem/contact/contact_force.hpp"
#include "polydem/geometry/overlap_wall.hpp"
#include "polydem/simulation/activity_state.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace polydem {

// Activity-aware stepping's pairs of the awake particles active[k0, k1):
// the pairs (i, j > i) whose j is awake too (not asleep, nor woken in this
// step), in list order: f(its place in the list, the pair). Returns how many.
template <class F>
std::size_t System::for_awake_pairs(const Activity& a, std::vector<CandidatePair>& list, std::size_t k0,
                                    std::size_t k1, F&& f) {
  std::size_t count = 0;
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t i = a.active[k];
    for (std::uint32_t e = a.own_start[i]; e < a.own_start[i + 1]; ++e) {
      CandidatePair& c = list[e];
      if (a.awake[c.j] != Activity::kAwake) continue;
      ++count;
      f(e, c);
    }
  }
  return count;
}

// One listed pair: its contact, force on j, torques and energy terms into
// `out`, its spring advanced; returns whether it touches.
template <class Normal, class Tangential>
bool System::pair_force(CandidatePair& c, ContactResult& out, const typename Normal::Params& np,
                        const typename Tangential::Params& tp, std::size_t cache_begin, std::size_t cache_end) {
  const bool rotation = s_.params.rotation;
  const std::uint32_t i = c.i, j = c.j;
  // Certified apart at an earlier pass, and neither body can have closed
  // the gap since: not touching, as the narrow phase would find (its
  // spring is already 0). Exact, so results do not change.
  const double moved = s_.moved[i] + s_.moved[j];
  if (moved < c.apart) return false;
  Vec2 d(s_.p.x[j] - s_.p.x[i], s_.p.y[j] - s_.p.y[i]);
  if (s_.params.box.is_periodic()) d = s_.params.box.minimum_image(d);  // j's image nearest to i
  const double reach = s_.radius[i] + s_.radius[j];
  const bool was_touching = c.in_contact;
  c.in_contact = false;
  // A pair found apart by `gap` [m] (a lower bound on the distance) stays
  // apart while its bodies' move bounds grow by less than the gap in all;
  // the margin (1e-9 of the reach) covers the narrow phase's round-off.
  auto certify = [&](double gap) { c.apart = gap - 1e-9 * reach - moved; };
  const double d2 = d.squaredNorm();
  if (d2 >= reach * reach) {
    c.spring = 0.0;
    certify(std::sqrt(d2) - reach);
    return false;
  }
  // The lazy cache of transforms holds the bodies in [cache_begin,
  // cache_end): a thread of a team caches only the particles it owns (no
  // two threads write the same entry) and computes the others' rotations
  // itself (the same values).
  auto cached = [&](std::uint32_t k) { return k >= cache_begin && k < cache_end; };
  const Transform xi = cached(i) ? s_.transform(i) : Transform(Vec2(s_.p.x[i], s_.p.y[i]), Rot::from_angle(s_.p.angle[i]));
  const Transform xj(xi.position + d, cached(j) ? s_.transform(j).rotation : Rot::from_angle(s_.p.angle[j]));
  const ContactGeometry g =
      collide(s_.shapes[s_.p.shape[i]], xi, s_.shapes[s_.p.shape[j]], xj, s_.params.tolerances, Normal::needs_area);
  if (!g.touching) {
    c.spring = 0.0;
    certify(g.gap);
    return false;
  }
  c.in_contact = true;
  const double mi = s_.p.mass[i], mj = s_.p.mass[j];
  const double m_eff = mi * mj / (mi + mj);
  // Velocity of each body's material point at the contact: v + omega x arm.
  Vec2 vrel(s_.p.vx[j] - s_.p.vx[i], s_.p.vy[j] - s_.p.vy[i]);
  if (rotation) vrel += s_.p.omega[j] * perp_ccw(g.arm_j) - s_.p.omega[i] * perp_ccw(g.arm_i);
  out = contact_force<Normal, Tangential>(np, tp, g, m_eff, vrel, c.spring, s_.params.dt, rotation,
                                          std::min(s_.size[i], s_.size[j]));
  out.started = !was_touching;
  return true;
}

// A touching pair's contribution to the statistics.
template <class Normal>
void System::tally(ContactStats& st, const CandidatePair& c, const ContactResult& r) {
  ++st.contacts;
  if (r.depth_ratio > st.max_depth_ratio) {
    st.max_depth_ratio = r.depth_ratio;
    st.deepest_i = c.i;
    st.deepest_j = c.j;
  }
  st.sliding += r.sliding;
  st.started += r.started;
  st.elastic_bound += r.elastic_bound;
  if constexpr (Normal::has_potential) st.elastic_energy += r.elastic_energy;
}

// A touching pair's force and torques, added to those of its two particles
// that lie in the slots [begin, end).
void System::apply(const CandidatePair& c, const ContactResult& r, std::size_t begin, std::size_t end) {
  add_forces({c.i, c.j, r.force.x(), r.force.y(), r.torque_i, r.torque_j}, begin, end, nullptr);
}

// The same for a pair's result kept for later; with `touching`, the
// particles it reaches in [begin, end) are marked as touching.
void System::add_forces(const PairForce& f, std::size_t begin, std::size_t end, std::uint8_t* touching) {
  if (f.j >= begin && f.j < end) {
    s_.p.fx[f.j] += f.fx;
    s_.p.fy[f.j] += f.fy;
    if (s_.params.rotation) s_.p.torque[f.j] += f.torque_j;
    if (touching) touching[f.j] = 1;
  }
  if (f.i >= begin && f.i < end) {
    s_.p.fx[f.i] -= f.fx;
    s_.p.fy[f.i] -= f.fy;
    if (s_.params.rotation) s_.p.torque[f.i] += f.torque_i;
    if (touching) touching[f.i] = 1;
  }
}

// Stages 4-5 for the calling thread of the team; without walls the pass is
// owned_contacts(), below. In a walled box: 4, each thread takes its pairs
// (brute force: its share of the pair list, consecutive and ascending runs
// in thread order; activity-aware: the pairs (i, j > i) of the awake
// particles in its slice whose j is awake too, which is again a run of the
// list in thread order), computes their contacts, advancing each pair's
// own spring, and keeps the touching pairs' results; 5, after a wait, one
// thread adds them all in thread order (the order of the pair list) and
// then the walls' contacts, while the others wait. Each particle's sum
// runs in that order whatever the thread count and the shares
// (bit-identical results).
template <class Normal, class Tangential>
void System::contacts(Team& tm, bool aware, const typename Normal::Params& np, const typename Tangential::Params& tp) {
  if (s_.params.box.kind != BoundaryKind::walls) {
    owned_contacts<Normal, Tangential>(tm, aware, np, tp);
    return;
  }
  auto& list = s_.pairs.pairs();
  const std::size_t team = tm.size(), me = tm.rank();
  TeamSlot& slot = team_[me];
  std::vector<Touch>& mine = slot.touches;
  mine.clear();
  ContactResult r;
  // The slots whose forces this thread sums, [begin, end).
  std::size_t begin = 0, end = s_.p.size();
  tm.mark();
  if (aware) {
    const Activity& a = *act_;
    const auto [k0, k1] = tm.slice(executor_.awake_share(), a.active.size());  // the same slice as in every stage
    slot.candidates = for_awake_pairs(a, list, k0, k1, [&](std::size_t e, CandidatePair& c) {
      if (pair_force<Normal, Tangential>(c, r, np, tp)) mine.push_back({e, r});
    });
    begin = k0 == k1 ? 0 : a.active[k0];
    end = k0 == k1 ? 0 : std::size_t{a.active[k1 - 1]} + 1;
  } else {
    if (team > 1) {
      begin = slot.own_begin;
      end = slot.own_end;
    }
    const auto [k0, k1] = tm.slice(executor_.pair_share(), list.size());
    for (std::size_t k = k0; k < k1; ++k)
      if (pair_force<Normal, Tangential>(list[k], r, np, tp, begin, end)) mine.push_back({k, r});
    slot.candidates = k1 - k0;
  }
  tm.charge_pairs();
  tm.barrier();
  tm.mark();
  // 5. One thread adds every touching pair's result, thread after thread
  // (the order of the pair list), then the walls' contacts, and the
  // statistics with them; the others wait.
  tm.once([&] {
    ContactStats st = no_contacts();
    for (std::size_t t = 0; t < team; ++t) {
      st.candidates += team_[t].candidates;
      for (const Touch& x : team_[t].touches) {
        const CandidatePair& c = list[x.k];
        if (!halo_ || !s_.ghost[c.i]) tally<Normal>(st, c, x.r);  // counted by the owner of its i
        add_forces({c.i, c.j, x.r.force.x(), x.r.force.y(), x.r.torque_i, x.r.torque_j}, 0, s_.p.size(),
                   aware ? act_->touching.data() : nullptr);
      }
    }
    if (aware) wall_pass<Normal, Tangential>(np, tp, st, act_->active.data(), act_->active.size());
    else wall_pass<Normal, Tangential>(np, tp, st, nullptr, s_.p.size());
    s_.collisions += st.started;
    s_.stats = st;
  });
  slot.deepest = s_.stats.max_depth_ratio;  // read after once()'s wait
}

// Stages 4-5 without walls, for both steppers. Thread t takes the pairs
// (i, j > i) of its own particles (brute force: its run of slots;
// activity-aware: its slice of the awake list, with an awake j), a run of
// the pair list after those of threads 0 to t - 1; a particle of t's
// particles therefore gets its forces from pairs of threads 0 to t, in that
// order. Thread 0 adds each touching pair's result at once (every term of
// its particles is its own); a later thread holds its results until the
// earlier threads are done, then adds what they handed over for its
// particles and then its own. Each particle's sum runs in the order of the
// pair list, as with one thread (bit-identical results), and no thread
// reads another's results but the few pairs that cross from one thread's
// particles to the next's: every thread reading all results (as contacts()
// does for walled boxes) moved each touching pair's cache lines from core
// to core at every step, and two threads ran the clustered gas no faster
// than one.
template <class Normal, class Tangential>
void System::owned_contacts(Team& tm, bool aware, const typename Normal::Params& np,
                            const typename Tangential::Params& tp) {
  auto& list = s_.pairs.pairs();
  const std::size_t team = tm.size(), me = tm.rank();
  TeamSlot& slot = team_[me];
  // This thread's particles lie in the slots [begin, end).
  std::size_t k0 = 0, k1 = 0, begin = 0, end = s_.p.size();
  if (aware) {
    std::tie(k0, k1) = tm.slice(executor_.awake_share(), act_->active.size());  // the same slice as in every stage
    begin = k0 == k1 ? 0 : act_->active[k0];
    end = k0 == k1 ? 0 : std::size_t{act_->active[k1 - 1]} + 1;
  } else if (team > 1) {
    begin = slot.own_begin;
    end = slot.own_end;
  }
  std::uint8_t* touching = aware ? act_->touching.data() : nullptr;
  const bool first = me == 0;
  slot.handoff.clear();
  slot.held.clear();
  slot.bounds.clear();
  ContactStats st = no_contacts();
  ContactResult r;
  std::size_t candidates = 0;
  tm.mark();
  // A touching pair's result: into the statistics, and added (the first
  // thread) or held; handed over too when a later thread sums j. A later
  // thread's sums of bounds merge from `bounds`, in order.
  // Spread over processes, a pair is counted by the owner of its i.
  const std::uint8_t* ghost = halo_ ? s_.ghost.data() : nullptr;
  auto touched = [&](const CandidatePair& c) {
    if (!ghost || !ghost[c.i]) tally<Normal>(st, c, r);
    else r.elastic_bound = r.elastic_energy = 0.0;  // its bounds are its owner's
    if (!first) {
      slot.bounds.push_back(r.elastic_bound);
      if constexpr (Normal::has_potential) slot.bounds.push_back(r.elastic_energy);
    }
    const PairForce f{c.i, c.j, r.force.x(), r.force.y(), r.torque_i, r.torque_j};
    if (c.j >= end) slot.handoff.push_back(f);
    if (first) add_forces(f, begin, end, touching);
    else slot.held.push_back(f);
  };
  if (aware) {
    candidates = for_awake_pairs(*act_, list, k0, k1, [&](std::size_t, CandidatePair& c) {
      if (pair_force<Normal, Tangential>(c, r, np, tp, begin, end)) touched(c);
    });
  } else {
    // The list is sorted by (i, j): this thread's pairs are one run of it.
    auto from = [&](std::size_t slot_i) {
      return static_cast<std::size_t>(
          std::partition_point(list.begin(), list.end(), [&](const CandidatePair& c) { return c.i < slot_i; }) -
          list.begin());
    };
    const std::size_t e0 = from(begin), e1 = from(end);
    for (std::size_t e = e0; e < e1; ++e)
      if (pair_force<Normal, Tangential>(list[e], r, np, tp, begin, end)) touched(list[e]);
    candidates = e1 - e0;
  }
  slot.candidates = candidates;
  slot.partial = st;
  if (team == 1) {
    st.candidates = candidates;
    slot.deepest = st.max_depth_ratio;
    s_.collisions += st.started;
    s_.stats = st;
    return;
  }
  tm.charge_pairs();
  tm.barrier();
  tm.mark();
  // Every thread's copy of the pass's deepest overlap (brute force's team
  // decides from it, every thread alike, whether to leave its region).
  double deepest = 0.0;
  for (std::size_t t = 0; t < team; ++t) deepest = std::max(deepest, team_[t].partial.max_depth_ratio);
  slot.deepest = deepest;
  if (!first) {
    // What the earlier threads handed over for this thread's particles (j's
    // side: their i lie before `begin`), in thread order, then this
    // thread's own results.
    for (std::size_t t = 0; t < me; ++t)
      for (const PairForce& f : team_[t].handoff) add_forces(f, begin, end, touching);
    for (const PairForce& f : slot.held) add_forces(f, begin, end, touching);
    return;
  }
  // Thread 0: the statistics of the later threads, merged in thread order.
  st.candidates = candidates;
  for (std::size_t t = 1; t < team; ++t) {
    const TeamSlot& u = team_[t];
    const ContactStats& q = u.partial;
    st.candidates += u.candidates;
    st.contacts += q.contacts;
    st.sliding += q.sliding;
    st.started += q.started;
    if (q.max_depth_ratio > st.max_depth_ratio) {
      st.max_depth_ratio = q.max_depth_ratio;
      st.deepest_i = q.deepest_i;
      st.deepest_j = q.deepest_j;
    }
    for (std::size_t b = 0; b < u.bounds.size();) {
      st.elastic_bound += u.bounds[b++];
      if constexpr (Normal::has_potential) st.elastic_energy += u.bounds[b++];
    }
  }
  s_.collisions += st.started;
  s_.stats = st;
}

// Rigid walls: the box's four sides as immobile half-planes. A wall is body
// j of infinite mass (m_eff = m_i, zero velocity); its spring per particle
// and side lives in s_.wall_spring.
template <class Normal, class Tangential>
void System::wall_pass(const typename Normal::Params& np, const typename Tangential::Params& tp, ContactStats& st,
                       const std::uint32_t* which, std::size_t count) {
  const Box& b = s_.params.box;
  const Vec2 normals[4] = {Vec2(-1, 0), Vec2(1, 0), Vec2(0, -1), Vec2(0, 1)};
  const double offsets[4] = {-b.lower.x(), b.lower.x() + b.size.x(), -b.lower.y(), b.lower.y() + b.size.y()};
  const bool rotation = s_.params.rotation;
  s_.wall_spring.resize(s_.p.size());
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t i = which ? which[k] : static_cast<std::uint32_t>(k);
    if (s_.ghost[i]) continue;  // its owner's: refreshed after the step
    const double r = s_.radius[i];
    const double reach[4] = {b.lower.x() + r - s_.p.x[i], s_.p.x[i] + r - offsets[1], b.lower.y() + r - s_.p.y[i],
                             s_.p.y[i] + r - offsets[3]};
    for (int w = 0; w < 4; ++w) {
      if (reach[w] <= 0.0) {
        s_.wall_spring[i][static_cast<std::size_t>(w)] = 0.0;
        continue;
      }
      const ContactGeometry g = overlap_wall(s_.shapes[s_.p.shape[i]], s_.transform(i), normals[w], offsets[w], Normal::needs_area);
      if (!g.touching) {
        s_.wall_spring[i][static_cast<std::size_t>(w)] = 0.0;
        continue;
      }
      if (which) act_->touching[i] = 1;  // activity-aware: it touched something in this step
      Vec2 vrel(-s_.p.vx[i], -s_.p.vy[i]);  // the wall's contact point is at rest
      if (rotation) vrel -= s_.p.omega[i] * perp_ccw(g.arm_i);
      const ContactResult r = contact_force<Normal, Tangential>(np, tp, g, s_.p.mass[i], vrel,
                                                                s_.wall_spring[i][static_cast<std::size_t>(w)],
                                                                s_.params.dt, rotation, s_.size[i]);
      CandidatePair wall;  // particle i against the wall, as body j
      wall.i = i;
      wall.j = ContactStats::kWall;
      tally<Normal>(st, wall, r);
      apply(wall, r, i, i + 1);  // i's side only
    }
  }
}

// This thread's run of slots (its run of the integrator's blocks), recorded.
std::pair<std::size_t, std::size_t> System::own_particles(Team& team) {
  const std::size_t n = s_.p.size(), block = integrator_->block(), blocks = (n + block - 1) / block;
  const auto [b0, b1] = team.slice(executor_.particle_share(), blocks);  // the integrator's runs
  const std::size_t begin = std::min(n, b0 * block), end = std::max(begin, std::min(n, b1 * block));
  TeamSlot& t = team_[team.rank()];
  t.own_begin = begin;
  t.own_end = end;
  return {begin, end};
}

// Stages 4-5, called by every thread of the team (or the one thread) once
// stage 2 has cleared the forces: `aware`, the activity-aware stepper's
// pairs (else every listed pair).
void System::compute_forces(Team& team, bool aware) {
  // The one dispatch on the scene's laws: a template per combination.
  visit_laws(s_.params.contact, [&](auto n, const auto& np, auto t, const auto& tp) {
    contacts<decltype(n), decltype(t)>(team, aware, np, tp);
  });
}

}  // namespace polydem
