// Moving particles between processes, as the System sees it: a particle
// travels as a record of bytes that holds every value it carries (the
// arrays checkpoints save, its key, its springs against the walls, the
// integrator's history and mid-step values), and its pairs' springs travel
// by the particles' ids. The layer that spreads a system over processes
// (lib/polydem/parallel) decides who gets which record; the System packs,
// unpacks and rebuilds its slots, and knows nothing of the processes.
#include "polydem/simulation/activity_state.hpp"

#include "polydem/core/error.hpp"
#include "polydem/core/permute.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <type_traits>

namespace polydem {

void System::attach_halo(Halo* halo) { halo_ = halo; }

void System::make_part(std::size_t total) {
  require(s_.p.size() == 0 && s_.steps == 0 && s_.pairs.builds() == 0 && !halo_, "System::make_part",
          "only a System that holds no particle, has not stepped and is not spread over processes becomes a part");
  require(total >= 1 && total < SystemState::kNotHere, "System::make_part",
          "total = " + std::to_string(total) + " particles; allowed: 1 to " + std::to_string(SystemState::kNotHere - 1));
  s_.total = total;
  s_.slot_of.assign(total, SystemState::kNotHere);
  s_.prepared = false;
}

void System::set_ghost(std::size_t i, bool ghost) {
  require(i < s_.p.size(), "System::set_ghost", "particle index out of range");
  s_.ghost[i] = ghost ? 1 : 0;
}

// Every array a record holds, in the records' order. Each is sized to the
// slots first, so that every process (whatever it has done so far, and
// with no particles at all) writes the same layout: arrays a scheme fills
// only once stepping starts (Verlet's half steps) travel as zeros before.
// With `stepper`, the activity-aware stepper's arrays too, once it has
// set them (every process prepares at the same step).
template <class F>
void System::for_each_moving_array(F&& f, bool stepper) {
  const std::size_t n = s_.p.size();
  const bool walls = s_.params.box.kind == BoundaryKind::walls;
  s_.for_each_slot_array([&](auto& v, SystemState::Kept kept) {
    if (kept == SystemState::Kept::derived) return;
    if (kept == SystemState::Kept::saved_or_empty && !walls) return;  // the walls' springs
    v.resize(n);
    f(v);
  });
  f(s_.key);
  integrator_->for_each_slot_array([&](std::vector<double>& v) {
    v.resize(n);
    f(v);
  });
  if (stepper && act_ && act_->ready)
    act_->for_each_slot_array([&](auto& v, SystemState::Kept) {
      v.resize(n);
      f(v);
    });
}

std::size_t System::record_bytes(bool stepper) {
  std::size_t bytes = 0;
  for_each_moving_array([&](auto& v) { bytes += sizeof(v[0]); }, stepper);
  return bytes;
}

void System::pack_record(std::size_t i, std::byte* out, bool stepper) {
  if (!stepper && s_.stale) materialize();  // a copy of the particles: the sleepers where they are now
  for_each_moving_array(
      [&](auto& v) {
        std::memcpy(out, &v[i], sizeof(v[i]));
        out += sizeof(v[i]);
      },
      stepper);
}

void System::unpack_record(std::size_t i, const std::byte* in) {
  const std::uint32_t id = s_.p.id[i];
  const bool aware = act_ && act_->ready;
  const std::uint8_t before = aware ? act_->awake[i] : 0;
  for_each_moving_array([&](auto& v) {
    std::memcpy(&v[i], in, sizeof(v[i]));
    in += sizeof(v[i]);
  });
  if (s_.p.id[i] != id) throw SimulationError("System::unpack_record: a record of another particle");
  if (aware && act_->awake[i] != before) act_->flips.emplace_back(static_cast<std::uint32_t>(i), before);
  integrator_->slots_changed(i);
  s_.xf_stamp[i] = 0;  // its transform is recomputed on first use
}

void System::set_clocks(const System& from, std::uint64_t collisions, const ContactStats& stats) {
  s_.prepared = from.s_.prepared;
  s_.time = from.s_.time;
  s_.steps = from.s_.steps;
  s_.params.dt = from.s_.params.dt;
  s_.guard_energy = from.s_.guard_energy;
  s_.guard_time = from.s_.guard_time;
  s_.next_reorder_build = from.s_.next_reorder_build;
  s_.collisions = collisions;
  s_.stats = stats;
  if (s_.prepared) integrator_->prepare_step(s_.p, s_.params.dt, false);  // the history's time step is dt
}

std::vector<std::byte> System::clock_bytes() const {
  std::vector<std::byte> out;
  s_.for_each_clock([&](const auto& v) {
    static_assert(std::is_trivially_copyable_v<std::decay_t<decltype(v)>>);
    const auto* b = reinterpret_cast<const std::byte*>(&v);
    out.insert(out.end(), b, b + sizeof v);
  });
  return out;
}

void System::set_clock_bytes(std::span<const std::byte> bytes) {
  std::size_t need = 0;
  s_.for_each_clock([&](const auto& v) { need += sizeof v; });
  require(bytes.size() == need, "System::set_clock_bytes",
          std::to_string(bytes.size()) + " bytes; a System's clocks take " + std::to_string(need));
  std::size_t at = 0;
  s_.for_each_clock([&](auto& v) {
    std::memcpy(&v, bytes.data() + at, sizeof v);
    at += sizeof v;
  });
  if (s_.prepared) integrator_->prepare_step(s_.p, s_.params.dt, false);  // as set_clocks()
}

void System::adopt_records(std::span<const std::byte> records, std::span<const std::uint8_t> record_ghost,
                           std::span<const SpringRecord> pairs, std::span<const double> x0, std::span<const double> y0,
                           std::uint64_t builds) {
  const std::size_t m = record_ghost.size();
  require(s_.p.size() == 0, "System::adopt_records", "only a part that holds no particle adopts records");
  require(x0.size() == m && y0.size() == m, "System::adopt_records", "one build position per record");
  // Where a record holds the particle's id.
  std::size_t width = 0, id_at = 0;
  for_each_moving_array([&](auto& v) {
    if (static_cast<const void*>(&v) == static_cast<const void*>(&s_.p.id)) id_at = width;
    width += sizeof(v[0]);
  });
  redistribute({}, records, record_ghost, {});
  // The build positions by the new slots (the records are sorted by key).
  std::vector<double> bx(m), by(m);
  for (std::size_t k = 0; k < m; ++k) {
    std::uint32_t id = 0;
    std::memcpy(&id, records.data() + k * width + id_at, sizeof id);
    const std::size_t slot = index_of(id);
    bx[slot] = x0[k];
    by[slot] = y0[k];
  }
  restore_pair_list(pairs, std::move(bx), std::move(by), builds);
  reset_move_bounds();
}

// The pairs of `records` whose particles are both here and not both ghosts,
// in slots (i < j), sorted, each once.
std::vector<CandidatePair> System::pairs_here(std::span<const SpringRecord> records) const {
  std::vector<CandidatePair> list;
  for (const SpringRecord& h : records) {
    const std::uint32_t a = s_.slot_of[h.a], b = s_.slot_of[h.b];
    if (a == SystemState::kNotHere || b == SystemState::kNotHere || (s_.ghost[a] && s_.ghost[b])) continue;
    CandidatePair c;
    c.i = std::min(a, b);
    c.j = std::max(a, b);
    c.spring = h.spring;
    c.in_contact = h.touching != 0;
    list.push_back(c);
  }
  auto less = [](const CandidatePair& x, const CandidatePair& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; };
  std::sort(list.begin(), list.end(), less);
  list.erase(std::unique(list.begin(), list.end(),
                         [](const CandidatePair& x, const CandidatePair& y) { return x.i == y.i && x.j == y.j; }),
             list.end());
  return list;
}

System::ActivityClock System::activity_clock() const {
  if (!act_) return {};
  return {act_->list_expiry, act_->build_expiry, act_->stats};
}

void System::set_activity_clock(const ActivityClock& clock) {
  if (!act_) return;
  act_->list_expiry = clock.list_expiry;
  act_->build_expiry = clock.build_expiry;
  act_->stats = clock.stats;
}

void System::take_stepper_records() {
  if (!act_ || act_->ready) return;
  const std::size_t n = s_.p.size();
  act_->for_each_slot_array([&](auto& v, SystemState::Kept) { v.assign(n, {}); });
  act_->ready = true;  // the records that follow (redistribute()) set it all
}

void System::listed_pairs(std::vector<SpringRecord>& out) const {
  for (const CandidatePair& c : s_.pairs.pairs())
    out.push_back({s_.p.id[c.i], s_.p.id[c.j], c.spring, static_cast<std::uint8_t>(c.in_contact)});
}

void System::restore_pair_list(std::span<const SpringRecord> pairs, std::vector<double> x0, std::vector<double> y0,
                               std::uint64_t builds) {
  if (act_ && s_.pairs.builds() == 0) s_.pairs = PairList(activity_list_skin());  // as prepare() would have made it
  s_.pairs.restore(pairs_here(pairs), std::move(x0), std::move(y0), builds);
  drop_certificates();
  if (act_ && act_->ready) activity_relist();  // the stepper's view of the list
}

void System::springs_of(std::span<const std::uint8_t> marked, std::vector<SpringRecord>& out) const {
  for (const CandidatePair& c : s_.pairs.pairs())
    if ((marked[c.i] || marked[c.j]) && (c.spring != 0.0 || c.in_contact))
      out.push_back({s_.p.id[c.i], s_.p.id[c.j], c.spring, static_cast<std::uint8_t>(c.in_contact)});
}

void System::redistribute(std::span<const std::uint8_t> keep, std::span<const std::byte> records,
                          std::span<const std::uint8_t> record_ghost, std::span<const SpringRecord> springs,
                          bool keep_list) {
  const std::size_t n = s_.p.size(), width = record_bytes(), arriving = record_ghost.size();
  require(keep.size() == n && records.size() == arriving * width, "System::redistribute",
          "the kept flags or the records do not fit the slots");
  require(!keep_list || arriving == 0, "System::redistribute", "a list is kept only when no particle arrives");
  // keep_list: the whole list and its build positions, for the kept slots.
  std::vector<SpringRecord> listed;
  std::vector<double> bx, by;
  if (keep_list) {
    listed_pairs(listed);
    for (std::size_t i = 0; i < n; ++i)
      if (keep[i]) {
        bx.push_back(s_.pairs.build_x()[i]);
        by.push_back(s_.pairs.build_y()[i]);
      }
  }
  // Every listed pair's history, by ids (slots change below): the list
  // holds only pairs this process computed (one of the two owned), so each
  // is right; those whose particles both stay here are kept below, and
  // the build that follows keeps those it lists again.
  std::vector<SpringRecord> history(springs.begin(), springs.end());
  for (const CandidatePair& c : s_.pairs.pairs())
    if (c.spring != 0.0 || c.in_contact)
      history.push_back({s_.p.id[c.i], s_.p.id[c.j], c.spring, static_cast<std::uint8_t>(c.in_contact)});
  // The kept slots first, in their order, then the records.
  std::vector<std::uint32_t> stay;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) stay.push_back(static_cast<std::uint32_t>(i));
  const std::size_t m = stay.size() + arriving;
  for (std::uint32_t& s : s_.slot_of) s = SystemState::kNotHere;
  const bool walls = s_.params.box.kind == BoundaryKind::walls, aware = act_ && act_->ready;
  auto compact = [&](auto& v) {  // the kept slots first, room for the records after
    if (v.size() < n) v.resize(n);  // not in use yet (a System that has not stepped): zeros
    const auto w = v;
    v.resize(stay.size());
    for (std::size_t k = 0; k < stay.size(); ++k) v[k] = w[stay[k]];
    v.resize(m);
  };
  s_.for_each_slot_array([&](auto& v, SystemState::Kept kept) {
    if (kept != SystemState::Kept::saved_or_empty || walls) compact(v);  // else not in use: the walls' springs
  });
  integrator_->for_each_slot_array([&](std::vector<double>& v) { compact(v); });
  if (aware) act_->for_each_slot_array([&](auto& v, SystemState::Kept) { compact(v); });
  for (std::size_t k = 0; k < stay.size(); ++k) s_.ghost[k] = keep[stay[k]] == 2 ? 1 : 0;
  for (std::size_t k = 0; k < arriving; ++k) {
    const std::size_t slot = stay.size() + k;
    std::size_t offset = 0;
    for_each_moving_array([&](auto& v) {
      std::memcpy(&v[slot], records.data() + k * width + offset, sizeof(v[slot]));
      offset += sizeof(v[slot]);
    });
    s_.ghost[slot] = record_ghost[k];
  }
  // What follows from the shapes.
  for (std::size_t k = 0; k < m; ++k) {
    require(s_.p.shape[k] < s_.shapes.size() && s_.p.id[k] < s_.slot_of.size(), "System::redistribute",
            "a corrupted record");
    derive_from_shape(k);
  }
  if (aware) activity_reslot();  // the awake list and the wake-ups in the new slots
  // The pair list in the new slots, with no pair yet: the histories are
  // put on it after the sort, for the build that follows to carry over.
  s_.pairs.pairs().clear();
  std::vector<std::uint32_t> order(m);
  for (std::size_t k = 0; k < m; ++k) order[k] = static_cast<std::uint32_t>(k);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return s_.key[a] < s_.key[b]; });
  permute_all(order);  // also sets slot_of
  integrator_->slots_changed(SIZE_MAX);
  if (keep_list) {
    std::vector<double> x0(m), y0(m);
    for (std::size_t k = 0; k < m; ++k) {
      x0[k] = bx[order[k]];
      y0[k] = by[order[k]];
    }
    restore_pair_list(listed, std::move(x0), std::move(y0), s_.pairs.builds());
    reset_move_bounds();
    return;
  }
  s_.pairs.pairs() = pairs_here(history);  // the build that follows carries them over
}

}  // namespace polydem
