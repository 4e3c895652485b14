// DomainSystem: one System over the ranks of a communicator, driving its
// halo (domain_halo.hpp); the whole system's hash, gathers and checkpoints.
#include "polydem/parallel/domain.hpp"

#include "polydem/core/error.hpp"
#include "polydem/parallel/domain_halo.hpp"
#include "polydem/simulation/state_hash.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>
#include <ostream>

namespace polydem::parallel {

using detail::append;
using detail::read;

namespace {

// The params, refused (InvalidArgument naming the field) before any rank
// duplicates the communicator.
const DomainParams& checked(const DomainParams& params) {
  require(params.rebalance_every >= 0, "DomainParams", "rebalance_every must be >= 0 list builds (0: by imbalance only)");
  require(std::isfinite(params.imbalance_limit) && (params.imbalance_limit == 0.0 || params.imbalance_limit >= 1.0),
          "DomainParams", "imbalance_limit must be 0 (off) or >= 1");
  require(std::isfinite(params.work_imbalance_limit) &&
              (params.work_imbalance_limit == 0.0 || params.work_imbalance_limit >= 1.0),
          "DomainParams", "work_imbalance_limit must be 0 (off) or >= 1");
  require(params.wait_slice_us == 0.0 || (params.wait_slice_us >= 100.0 && params.wait_slice_us <= 1e5), "DomainParams",
          "wait_slice_us must be 0 (the system's slice) or 100 to 100000 microseconds");
  return params;
}

}  // namespace

DomainSystem::DomainSystem(System system, MPI_Comm comm, const DomainParams& params)
    : domain_(std::make_unique<detail::Domain>(comm, checked(params))), system_(std::move(system)) {
  const bool from_root = domain_->first_split(system_);
  system_.attach_halo(domain_.get());
  if (from_root) domain_->adopt_from_root(system_);                    // a checkpoint, loaded on rank 0
  else if (system_.pair_list().builds() > 0) domain_->adopt(system_);  // a checkpoint, loaded on every rank
}

DomainSystem::~DomainSystem() { system_.attach_halo(nullptr); }

void DomainSystem::run(std::uint64_t steps) {
  // The slice was asked for by the thread that made this DomainSystem;
  // another thread stepping it asks for its own while it runs.
  std::optional<exec::WaitSlice> slice;
  if (!domain_->slice().mine()) slice.emplace(domain_->params().wait_slice_us);
  system_.run(steps);
}

std::uint64_t DomainSystem::state_hash() {
  // Every rank's owned particles to rank 0, in id order there.
  const Particles& p = system_.particles();
  std::vector<double> mine;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (system_.is_ghost(i)) continue;
    mine.push_back(static_cast<double>(p.id[i]));
    for (const auto* v : {&p.x, &p.y, &p.angle, &p.vx, &p.vy, &p.omega}) mine.push_back((*v)[i]);
  }
  const int k = domain_->ranks();
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(k)), at(static_cast<std::size_t>(k));
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, domain_->comm());
  std::vector<double> all;
  if (domain_->rank() == 0) {
    std::partial_sum(counts.begin(), counts.end() - 1, at.begin() + 1);
    all.resize(static_cast<std::size_t>(at.back() + counts.back()));
  }
  MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), at.data(), MPI_DOUBLE, 0, domain_->comm());
  unsigned long long h = 0;
  if (domain_->rank() == 0) {
    const std::size_t n = system_.total_particles();
    if (all.size() != 7 * n) throw SimulationError("DomainSystem::state_hash: particles lost or doubled");
    std::array<std::vector<double>, 6> by_id;
    for (auto& v : by_id) v.assign(n, std::nan(""));
    std::vector<bool> seen(n, false);
    for (std::size_t r = 0; r < n; ++r) {
      const auto id = static_cast<std::size_t>(all[7 * r]);
      if (id >= n || seen[id]) throw SimulationError("DomainSystem::state_hash: particles lost or doubled");
      seen[id] = true;
      for (std::size_t c = 0; c < 6; ++c) by_id[c][id] = all[7 * r + 1 + c];
    }
    h = polydem::state_hash(by_id[0], by_id[1], by_id[2], by_id[3], by_id[4], by_id[5]);
  }
  MPI_Bcast(&h, 1, MPI_UNSIGNED_LONG_LONG, 0, domain_->comm());
  return h;
}

std::vector<std::byte> DomainSystem::gather_bytes(const std::vector<std::byte>& mine) {
  // Each rank's bytes to rank 0 in rank order, point to point and in pieces
  // (MPI's counts and displacements are ints): no limit but rank 0's memory.
  const int k = domain_->ranks();
  const unsigned long long size = mine.size();
  std::vector<unsigned long long> sizes(static_cast<std::size_t>(k));
  MPI_Gather(&size, 1, MPI_UNSIGNED_LONG_LONG, sizes.data(), 1, MPI_UNSIGNED_LONG_LONG, 0, domain_->comm());
  std::vector<std::byte> all;
  if (domain_->rank() != 0) {
    detail::send_pieces(mine.data(), mine.size(), 0, detail::kGatherTag, domain_->comm(), domain_->stats);
    return all;
  }
  all.resize(static_cast<std::size_t>(std::accumulate(sizes.begin(), sizes.end(), 0ull)));
  std::copy(mine.begin(), mine.end(), all.begin());
  std::size_t at = mine.size();
  for (int q = 1; q < k; ++q) {
    detail::recv_pieces(all.data() + at, static_cast<std::size_t>(sizes[static_cast<std::size_t>(q)]), q,
                        detail::kGatherTag, domain_->comm());
    at += static_cast<std::size_t>(sizes[static_cast<std::size_t>(q)]);
  }
  return all;
}

ContactStats DomainSystem::contact_stats() {
  const ContactStats& local = system_.contact_stats();
  ContactStats st = local;
  st.candidates = domain_->sum(std::uint64_t{local.candidates});
  st.contacts = domain_->sum(std::uint64_t{local.contacts});
  st.sliding = domain_->sum(std::uint64_t{local.sliding});
  st.started = domain_->sum(std::uint64_t{local.started});
  st.elastic_bound = domain_->sum(local.elastic_bound);
  st.elastic_energy = domain_->sum(local.elastic_energy);
  st.max_depth_ratio = domain_->max(local.max_depth_ratio);
  st.deepest_i = st.deepest_j = 0;
  return st;
}

System::ActivityClock DomainSystem::activity_clock() {
  System::ActivityClock c = system_.activity_clock();
  // Each rank's list_expiry bounds its own sleepers: the whole system's is
  // the earliest. The build's, the rebuilds and the skipped steps are the
  // same on every rank; the rest counts each rank's own particles.
  c.list_expiry = -domain_->max(-c.list_expiry);
  ActivityStats& a = c.stats;
  a.awake = domain_->sum(std::uint64_t{a.awake});
  a.wakes = domain_->sum(a.wakes);
  a.sleeps = domain_->sum(a.sleeps);
  a.late_wakes = domain_->sum(a.late_wakes);
  a.bound_checks = domain_->sum(a.bound_checks);
  a.awake_steps = domain_->sum(a.awake_steps);
  return c;
}

ActivityStats DomainSystem::activity_stats() { return activity_clock().stats; }

// Whether the activity-aware stepper's state is part of the records (it is
// set at the first step; the same on every rank).
bool DomainSystem::stepper_set() { return system_.record_bytes(true) != system_.record_bytes(false); }

// This rank's owned particles' records (with the stepper's state: `stepper`),
// each followed (with_build) by its position at the list's build and its id.
std::vector<std::byte> DomainSystem::owned_records(bool with_build, bool stepper) {
  const Particles& p = system_.particles();
  const std::size_t width = system_.record_bytes(stepper);
  std::vector<std::byte> mine;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (system_.is_ghost(i)) continue;
    mine.resize(mine.size() + width);
    system_.pack_record(i, mine.data() + mine.size() - width, stepper);
    if (!with_build) continue;
    append(mine, system_.pair_list().build_x()[i]);
    append(mine, system_.pair_list().build_y()[i]);
    append(mine, p.id[i]);
  }
  return mine;
}

void DomainSystem::gather(System& view) {
  // With the stepper's state once it is set (as save_state(), so that one
  // view serves both).
  const bool stepper = stepper_set();
  const std::size_t width = system_.record_bytes(stepper);
  const std::vector<std::byte> all = gather_bytes(owned_records(false, stepper));
  const ContactStats st = contact_stats();
  const std::uint64_t collisions = this->collisions();
  const System::ActivityClock clock = activity_clock();
  if (domain_->rank() != 0) return;
  if (stepper) view.take_stepper_records();
  if (view.record_bytes() != width || all.size() != width * system_.total_particles())
    throw SimulationError("DomainSystem::gather: the view is not a System of the same scene, or particles were lost");
  const std::vector<std::uint8_t> drop(view.particles().size(), 0), owned(system_.total_particles(), 0);
  view.redistribute(drop, all, owned, {});
  view.set_clocks(system_, collisions, st);
  view.set_activity_clock(clock);
}

void DomainSystem::save_state(System& view, std::ostream& out) {
  // Rank 0 gathers every rank's particles (records with their build
  // positions) and the pairs whose first particle each rank owns (so every
  // pair comes once), and writes the checkpoint of `view` made whole.
  // Activity-aware: with each particle's stepper state (once it is set,
  // at the first step), the view taking it too.
  const Particles& p = system_.particles();
  const bool stepper = stepper_set();
  const std::size_t width = system_.record_bytes(stepper);
  const std::vector<std::byte> mine = owned_records(true, stepper);
  std::vector<std::byte> pairs;
  for (const CandidatePair& c : system_.pair_list().pairs()) {
    if (system_.is_ghost(c.i)) continue;
    detail::append_spring(pairs, {p.id[c.i], p.id[c.j], c.spring, static_cast<std::uint8_t>(c.in_contact)});
  }
  const std::vector<std::byte> all = gather_bytes(mine);
  const std::vector<std::byte> all_pairs = gather_bytes(pairs);
  const ContactStats st = contact_stats();
  const std::uint64_t collisions = this->collisions();
  const System::ActivityClock clock = activity_clock();
  if (domain_->rank() != 0) return;
  if (stepper) view.take_stepper_records();
  const std::size_t stride = width + 2 * sizeof(double) + sizeof(std::uint32_t), n = system_.total_particles();
  if (view.record_bytes() != width || all.size() != stride * n)
    throw SimulationError("DomainSystem::save_state: the view is not a System of the same scene, or particles were lost");
  std::vector<std::byte> records(n * width);
  std::vector<double> bx(n), by(n);
  std::vector<std::uint32_t> ids(n);
  for (std::size_t r = 0; r < n; ++r) {
    std::memcpy(records.data() + r * width, all.data() + r * stride, width);
    bx[r] = read<double>(all.data() + r * stride + width);
    by[r] = read<double>(all.data() + r * stride + width + sizeof(double));
    ids[r] = read<std::uint32_t>(all.data() + r * stride + width + 2 * sizeof(double));
  }
  const std::vector<std::uint8_t> drop(view.particles().size(), 0), owned(n, 0);
  view.redistribute(drop, records, owned, {});
  // The build positions by the view's slots: record r is particle id(r).
  std::vector<double> x0(n), y0(n);
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t k = view.index_of(ids[r]);
    x0[k] = bx[r];
    y0[k] = by[r];
  }
  std::vector<System::SpringRecord> histories;
  for (std::size_t at = 0; at + detail::kSpringBytes <= all_pairs.size(); at += detail::kSpringBytes)
    histories.push_back(detail::read_spring(all_pairs.data() + at));
  view.restore_pair_list(histories, std::move(x0), std::move(y0), system_.pair_list().builds());
  view.set_clocks(system_, collisions, st);
  view.set_activity_clock(clock);
  view.save_state(out);
}

std::uint64_t DomainSystem::collisions() { return domain_->sum(system_.collisions()); }

double DomainSystem::imbalance() {
  std::size_t owned = 0;
  for (std::size_t i = 0; i < system_.particles().size(); ++i) owned += !system_.is_ghost(i);
  const double most = domain_->max(static_cast<double>(owned));
  return most / (static_cast<double>(system_.total_particles()) / domain_->ranks());
}

DomainStats DomainSystem::stats() const { return domain_->stats; }
int DomainSystem::rank() const { return domain_->rank(); }
int DomainSystem::ranks() const { return domain_->ranks(); }

}  // namespace polydem::parallel
