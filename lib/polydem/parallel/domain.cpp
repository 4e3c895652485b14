// The halo of a System spread over MPI ranks: the hand-over of particles
// at a list build, the adoption of a checkpoint, the ghosts' refresh after
// each step, and the cuts (domain_halo.hpp).
#include "polydem/parallel/domain_halo.hpp"

#include "polydem/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>

namespace polydem::parallel::detail {

std::vector<std::byte> Domain::exchange(const std::vector<std::vector<std::byte>>& out, std::vector<std::size_t>& from) {
  const auto k = static_cast<std::size_t>(ranks_);
  std::vector<long long> sizes(k), got(k);
  for (std::size_t q = 0; q < k; ++q) sizes[q] = static_cast<long long>(out[q].size());
  MPI_Alltoall(sizes.data(), 1, MPI_LONG_LONG, got.data(), 1, MPI_LONG_LONG, comm_);
  std::vector<int> send_counts(k), send_at(k), recv_counts(k), recv_at(k);
  std::vector<std::byte> send;
  from.assign(k + 1, 0);
  for (std::size_t q = 0; q < k; ++q) {
    if (sizes[q] > INT_MAX || got[q] > INT_MAX || send.size() > INT_MAX)
      throw SimulationError("DomainSystem: more than 2 GiB for one rank in one exchange");
    send_at[q] = static_cast<int>(send.size());
    send_counts[q] = static_cast<int>(sizes[q]);
    send.insert(send.end(), out[q].begin(), out[q].end());
    recv_counts[q] = static_cast<int>(got[q]);
    from[q + 1] = from[q] + static_cast<std::size_t>(got[q]);
    recv_at[q] = static_cast<int>(from[q]);
    if (static_cast<int>(q) != rank_ && sizes[q] > 0) {
      stats.bytes_sent += static_cast<std::uint64_t>(sizes[q]);
      ++stats.messages_sent;
    }
  }
  std::vector<std::byte> in(from[k]);
  MPI_Alltoallv(send.data(), send_counts.data(), send_at.data(), MPI_BYTE, in.data(), recv_counts.data(),
                recv_at.data(), MPI_BYTE, comm_);
  return in;
}

bool Domain::first_split(System& s) {
  const std::size_t n = s.total_particles(), k = static_cast<std::size_t>(ranks_), r = static_cast<std::size_t>(rank_);
  // What each rank holds: its particles, the whole system's count, whether
  // its list was built (a loaded checkpoint) and its stepper's state set.
  const bool stepper = s.record_bytes(true) != s.record_bytes(false);
  const unsigned long long mine[4] = {s.particles().size(), n, s.pair_list().builds() > 0 ? 1ull : 0ull, stepper ? 1ull : 0ull};
  std::vector<unsigned long long> all(4 * k);
  MPI_Allgather(mine, 4, MPI_UNSIGNED_LONG_LONG, all.data(), 4, MPI_UNSIGNED_LONG_LONG, comm_);
  bool every_whole = true, parts = true;
  for (std::size_t q = 0; q < k; ++q) {
    const unsigned long long held = all[4 * q], total = all[4 * q + 1], built = all[4 * q + 2];
    every_whole = every_whole && held == total && total == all[1] && built == all[2];
    parts = parts && total == all[1] && (q == 0 ? held == total : held == 0 && built == 0);
  }
  if (!every_whole && !parts) {
    std::string held;
    for (std::size_t q = 0; q < k; ++q)
      held += (q ? ", " : "") + std::to_string(all[4 * q]) + " of " + std::to_string(all[4 * q + 1]) +
              (all[4 * q + 2] ? " (a loaded checkpoint)" : "");
    throw InvalidArgument("DomainSystem: the ranks hold " + held +
                          " particles; allowed: every rank the whole system built alike (the same scene and seed, or "
                          "the same checkpoint loaded), or rank 0 the whole system (built, or a checkpoint loaded) "
                          "and every other rank an empty part of it (System::make_part, build_system_part)");
  }
  // A part beside a loaded checkpoint takes the stepper's state with its
  // records, as the whole has it.
  const bool adopt = parts && !every_whole && all[2] != 0;
  if (adopt && rank_ != 0 && all[3] != 0) s.take_stepper_records();
  // The same scene and settings on every rank, or the hand-overs would
  // not fit: the records' size, the shapes, the time step (a checkpoint's
  // parts take rank 0's, which set_dt() may have changed: not compared).
  double dt = adopt ? 0.0 : s.params().dt;
  unsigned long long dt_bits = 0;
  std::memcpy(&dt_bits, &dt, sizeof dt);
  const unsigned long long kind[3] = {s.record_bytes(), s.shape_count(), dt_bits};
  std::vector<unsigned long long> kinds(3 * k);
  MPI_Allgather(kind, 3, MPI_UNSIGNED_LONG_LONG, kinds.data(), 3, MPI_UNSIGNED_LONG_LONG, comm_);
  for (std::size_t q = 1; q < k; ++q)
    for (std::size_t f = 0; f < 3; ++f)
      if (kinds[3 * q + f] != kinds[f])
        throw InvalidArgument("DomainSystem: rank " + std::to_string(q) + "'s System is not rank 0's (" +
                              std::string(f == 0 ? "its particles' records differ in size" : f == 1 ? "other shapes" : "another dt") +
                              "); allowed: the same scene and settings on every rank");
  if (every_whole) {
    for (std::size_t i = 0; i < n; ++i) s.set_ghost(i, !(i >= n * r / k && i < n * (r + 1) / k));
    stats.owned = n * (r + 1) / k - n * r / k;
    stats.ghosts = n - stats.owned;
    return false;
  }
  if (adopt) return true;
  // Rank 0 sends each rank its run's records, in pieces (MPI's counts are
  // ints); it keeps run 0.
  const std::size_t width = s.record_bytes();  // not stepped: no stepper state yet, on any rank
  std::vector<std::byte> records;
  auto bounds = [&](std::size_t q) { return std::pair<std::size_t, std::size_t>(n * q / k, n * (q + 1) / k); };
  if (rank_ == 0) {
    for (std::size_t q = 1; q < k; ++q) {
      const auto [begin, end] = bounds(q);
      records.resize((end - begin) * width);
      for (std::size_t i = begin; i < end; ++i) s.pack_record(i, records.data() + (i - begin) * width);
      send_pieces(records.data(), records.size(), static_cast<int>(q), kSplitTag, comm_, stats);
    }
    std::vector<std::uint8_t> keep(n, 0);
    const auto [begin, end] = bounds(0);
    for (std::size_t i = begin; i < end; ++i) keep[i] = 1;
    s.redistribute(keep, {}, {}, {});
  } else {
    const auto [begin, end] = bounds(r);
    records.resize((end - begin) * width);
    recv_pieces(records.data(), records.size(), 0, kSplitTag, comm_);
    const std::vector<std::uint8_t> owned(end - begin, 0);
    s.redistribute({}, records, owned, {});
  }
  stats.owned = s.particles().size();
  stats.ghosts = 0;
  return false;
}

void Domain::adopt_from_root(System& s) {
  const std::size_t k = static_cast<std::size_t>(ranks_);
  // Rank 0's list skin (a part has not made its list yet) and clocks.
  double rmax = 0.0;
  for (std::size_t q = 0; q < s.shape_count(); ++q) rmax = std::max(rmax, s.shape(static_cast<std::uint32_t>(q)).bounding_radius());
  double skin = s.pair_list().skin();
  MPI_Bcast(&skin, 1, MPI_DOUBLE, 0, comm_);
  reach_ = 2.0 * rmax + 2.0 * skin;  // as adopt()
  std::vector<std::byte> clocks = s.clock_bytes();
  MPI_Bcast(clocks.data(), static_cast<int>(clocks.size()), MPI_BYTE, 0, comm_);
  System::ActivityClock clock = s.activity_clock();
  MPI_Bcast(&clock, static_cast<int>(sizeof clock), MPI_BYTE, 0, comm_);
  unsigned long long builds = s.pair_list().builds();
  MPI_Bcast(&builds, 1, MPI_UNSIGNED_LONG_LONG, 0, comm_);
  cut_owned(s, {}, {});  // from rank 0's particles: the others hold none
  const std::size_t width = s.record_bytes();
  if (rank_ == 0) {
    // Who holds each particle: its owner, and the ranks within reach as ghosts.
    const Particles& p = s.particles();
    const std::size_t n = p.size();
    std::vector<std::vector<std::uint32_t>> slots(k);
    std::vector<std::vector<std::uint8_t>> ghost(k);
    std::vector<int> near;
    for (std::size_t i = 0; i < n; ++i) {
      const int owner = partition_.owner(p.x[i], p.y[i]);
      ghost_ranks(s, p.x[i], p.y[i], owner, near);
      slots[static_cast<std::size_t>(owner)].push_back(static_cast<std::uint32_t>(i));
      ghost[static_cast<std::size_t>(owner)].push_back(0);
      for (const int q : near) {
        slots[static_cast<std::size_t>(q)].push_back(static_cast<std::uint32_t>(i));
        ghost[static_cast<std::size_t>(q)].push_back(1);
      }
    }
    std::vector<System::SpringRecord> listed;
    s.listed_pairs(listed);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> ends;  // each listed pair's slots
    ends.reserve(listed.size());
    for (const System::SpringRecord& c : listed)
      ends.emplace_back(static_cast<std::uint32_t>(s.index_of(c.a)), static_cast<std::uint32_t>(s.index_of(c.b)));
    std::vector<std::uint8_t> on(n, 0);  // for rank q: 1 owned there, 2 a ghost there
    std::vector<std::byte> records, pairs;
    std::vector<double> x0, y0;
    for (std::size_t q = 1; q < k; ++q) {
      const std::size_t m = slots[q].size();
      records.resize(m * width);
      x0.resize(m);
      y0.resize(m);
      for (std::size_t r = 0; r < m; ++r) {
        const std::uint32_t i = slots[q][r];
        s.pack_record(i, records.data() + r * width);
        x0[r] = s.pair_list().build_x()[i];
        y0[r] = s.pair_list().build_y()[i];
        on[i] = ghost[q][r] ? 2 : 1;
      }
      pairs.clear();
      for (std::size_t e = 0; e < listed.size(); ++e) {
        const System::SpringRecord& c = listed[e];
        const std::uint8_t a = on[ends[e].first], b = on[ends[e].second];
        if (a == 0 || b == 0 || (a == 2 && b == 2)) continue;
        append_spring(pairs, c);
      }
      for (const std::uint32_t i : slots[q]) on[i] = 0;
      const unsigned long long sizes[2] = {m, pairs.size()};
      MPI_Send(sizes, 2, MPI_UNSIGNED_LONG_LONG, static_cast<int>(q), kSplitTag, comm_);
      const int to = static_cast<int>(q);
      send_pieces(records.data(), records.size(), to, kSplitTag, comm_, stats);
      send_pieces(reinterpret_cast<const std::byte*>(ghost[q].data()), m, to, kSplitTag, comm_, stats);
      send_pieces(reinterpret_cast<const std::byte*>(x0.data()), m * sizeof(double), to, kSplitTag, comm_, stats);
      send_pieces(reinterpret_cast<const std::byte*>(y0.data()), m * sizeof(double), to, kSplitTag, comm_, stats);
      send_pieces(pairs.data(), pairs.size(), to, kSplitTag, comm_, stats);
      std::vector<std::uint32_t>().swap(slots[q]);
      std::vector<std::uint8_t>().swap(ghost[q]);
    }
    // Rank 0 keeps its own, with the list as it is (as adopt()).
    std::vector<std::uint8_t> keep(n, 0);
    for (std::size_t r = 0; r < slots[0].size(); ++r) keep[slots[0][r]] = ghost[0][r] ? 2 : 1;
    s.redistribute(keep, {}, {}, {}, true);
  } else {
    unsigned long long sizes[2] = {0, 0};
    MPI_Recv(sizes, 2, MPI_UNSIGNED_LONG_LONG, 0, kSplitTag, comm_, MPI_STATUS_IGNORE);
    const auto m = static_cast<std::size_t>(sizes[0]);
    std::vector<std::byte> records(m * width), pairs(static_cast<std::size_t>(sizes[1]));
    std::vector<std::uint8_t> ghost(m);
    std::vector<double> x0(m), y0(m);
    recv_pieces(records.data(), records.size(), 0, kSplitTag, comm_);
    recv_pieces(reinterpret_cast<std::byte*>(ghost.data()), m, 0, kSplitTag, comm_);
    recv_pieces(reinterpret_cast<std::byte*>(x0.data()), m * sizeof(double), 0, kSplitTag, comm_);
    recv_pieces(reinterpret_cast<std::byte*>(y0.data()), m * sizeof(double), 0, kSplitTag, comm_);
    recv_pieces(pairs.data(), pairs.size(), 0, kSplitTag, comm_);
    std::vector<System::SpringRecord> listed;
    for (std::size_t at = 0; at + kSpringBytes <= pairs.size(); at += kSpringBytes) listed.push_back(read_spring(pairs.data() + at));
    s.adopt_records(records, ghost, listed, x0, y0, builds);
    // The clocks are the whole's; its tallies stay with rank 0 (as adopt()).
    s.set_clock_bytes(clocks);
    s.set_clocks(s, 0, ContactStats{});
    const ActivityStats whole = clock.stats;
    clock.stats = ActivityStats{};
    clock.stats.rebuilds = whole.rebuilds;
    clock.stats.skipped_steps = whole.skipped_steps;
    s.set_activity_clock(clock);
  }
  // Who sends which ghost to whom, from each rank's own slots (in key
  // order, as adopt() finds them from the whole).
  for (auto& ids : send_ids_) ids.clear();
  for (auto& ids : recv_ids_) ids.clear();
  const Particles& p = s.particles();
  std::vector<int> near;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int owner = partition_.owner(p.x[i], p.y[i]);
    if (owner == rank_) {
      ghost_ranks(s, p.x[i], p.y[i], owner, near);
      for (const int q : near) send_ids_[static_cast<std::size_t>(q)].push_back(p.id[i]);
    } else {
      recv_ids_[static_cast<std::size_t>(owner)].push_back(p.id[i]);
    }
  }
  stats.owned = stats.ghosts = 0;
  for (std::size_t i = 0; i < p.size(); ++i) (s.is_ghost(i) ? stats.ghosts : stats.owned) += 1;
}

void Domain::ghost_ranks(const System& s, double x, double y, int owner, std::vector<int>& out) const {
  const SystemParams& sp = s.params();
  const double w = reach_;
  out.clear();
  const Box& box = sp.box;
  // Deep inside this rank's region (and, in a periodic box, away from its
  // sides): no other rank is within reach.
  const bool in_box = !box.is_periodic() || (x - w >= box.lower.x() && x + w < box.lower.x() + box.size.x() &&
                                             y - w >= box.lower.y() && y + w < box.lower.y() + box.size.y());
  if (owner == rank_ && in_box && partition_.inside_mine(x - w, y - w, x + w, y + w)) return;
  if (!box.is_periodic()) {
    partition_.near(x - w, y - w, x + w, y + w, out);
  } else {
    // The square around the particle and its images across the sides,
    // each clipped to the box (where every particle lies).
    const double lx = box.lower.x(), ly = box.lower.y(), ux = lx + box.size.x(), uy = ly + box.size.y();
    for (int sx = -1; sx <= 1; ++sx)
      for (int sy = -1; sy <= 1; ++sy) {
        const double cx = x + sx * box.size.x(), cy = y + sy * box.size.y();
        const double x0 = std::max(cx - w, lx), x1 = std::min(cx + w, ux), y0 = std::max(cy - w, ly), y1 = std::min(cy + w, uy);
        if (x0 <= x1 && y0 <= y1) partition_.near(x0, y0, x1, y1, out);
      }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  out.erase(std::remove(out.begin(), out.end(), owner), out.end());
}

void Domain::rebuild(System& s) {
  Scope busy(*this);
  double rmax = 0.0;
  for (std::size_t k = 0; k < s.shape_count(); ++k) rmax = std::max(rmax, s.shape(static_cast<std::uint32_t>(k)).bounding_radius());
  reach_ = 2.0 * rmax + s.pair_list().skin();  // the longest listed pair
  const Particles& p = s.particles();
  const std::size_t n = p.size(), width = s.record_bytes(), k = static_cast<std::size_t>(ranks_);
  const std::size_t stride = sizeof(Header) + width;
  // New cuts: at the first build, every rebalance_every builds, or when the
  // owned counts drift apart.
  std::size_t owned = 0;
  for (std::size_t i = 0; i < n; ++i) owned += !s.is_ghost(i);
  bool recut = !cut_ || (params_.rebalance_every > 0 && stats.rebuilds % static_cast<std::uint64_t>(params_.rebalance_every) == 0);
  if (!recut && params_.imbalance_limit > 0.0) {
    const double most = max(static_cast<double>(owned));
    const double mean = static_cast<double>(s.total_particles()) / static_cast<double>(ranks_);
    recut = most > params_.imbalance_limit * mean;
  }
  // Each particle's estimated work (1 + its contacts), and each rank's
  // measured seconds for its share: a rank that is slower per unit of work
  // (a slower core, a busier host) gets less of it.
  std::vector<float> weight;
  std::vector<float> shares;
  if (cut_) {
    std::vector<float> contacts(n, 0.0f);
    for (const CandidatePair& c : s.pair_list().pairs())
      if (c.in_contact) {
        contacts[c.i] += 1.0f;
        contacts[c.j] += 1.0f;
      }
    double work = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (!s.is_ghost(i)) {
        weight.push_back(1.0f + contacts[i]);
        work += weight.back();
      }
    std::vector<double> mine = {busy_, work}, all(2 * static_cast<std::size_t>(ranks_));
    MPI_Allgather(mine.data(), 2, MPI_DOUBLE, all.data(), 2, MPI_DOUBLE, comm_);
    double most = 0.0, mean = 0.0;
    for (int r = 0; r < ranks_; ++r) {
      most = std::max(most, all[2 * static_cast<std::size_t>(r)]);
      mean += all[2 * static_cast<std::size_t>(r)] / ranks_;
    }
    stats.work_imbalance = mean > 0.0 ? most / mean : 1.0;
    const bool by_work = params_.work_imbalance_limit > 0.0 && builds_since_cut_ >= 1 && mean > 0.0 &&
                         stats.work_imbalance > params_.work_imbalance_limit;
    if (by_work || recut) {
      for (int r = 0; r < ranks_; ++r) {
        const double secs = all[2 * static_cast<std::size_t>(r)], w = all[2 * static_cast<std::size_t>(r) + 1];
        shares.push_back(secs > 0.0 && w > 0.0 ? static_cast<float>(w / secs) : 0.0f);  // weight per second
      }
      const float fastest = *std::max_element(shares.begin(), shares.end());
      for (float& v : shares) v = fastest > 0.0f ? std::max(v, 0.05f * fastest) : 1.0f;
      if (by_work && !recut) ++stats.work_cuts;
      recut = true;
    }
  }
  if (recut) cut_owned(s, weight, shares);
  ++builds_since_cut_;
  // 1. Each owned particle to the owner of its region, with its pairs' springs.
  std::vector<std::uint8_t> keep(n, 0), leaving(n, 0);
  std::vector<int> dest(n, -1);
  std::vector<std::vector<std::byte>> out(k);
  for (std::size_t i = 0; i < n; ++i) {
    if (s.is_ghost(i)) continue;
    const int q = partition_.inside_mine(p.x[i], p.y[i], p.x[i], p.y[i]) ? rank_ : partition_.owner(p.x[i], p.y[i]);
    if (q == rank_) {
      keep[i] = 1;
      continue;
    }
    dest[i] = q;
    leaving[i] = 1;
  }
  std::vector<System::SpringRecord> springs;
  s.springs_of(leaving, springs);
  std::vector<std::vector<System::SpringRecord>> spring_out(k);
  for (const System::SpringRecord& r : springs) {
    int to_a = -1;
    for (const std::uint32_t id : {r.a, r.b}) {
      const std::size_t i = s.index_of(id);
      if (!leaving[i] || dest[i] == to_a) continue;
      spring_out[static_cast<std::size_t>(dest[i])].push_back(r);
      to_a = dest[i];
    }
  }
  // Each rank's message: the particles, then the springs.
  std::vector<std::size_t> count(k, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (leaving[i]) ++count[static_cast<std::size_t>(dest[i])];
  for (std::size_t q = 0; q < k; ++q) append(out[q], static_cast<std::uint64_t>(count[q]));
  std::vector<std::byte> record(width);
  for (std::size_t i = 0; i < n; ++i) {
    if (!leaving[i]) continue;
    auto& o = out[static_cast<std::size_t>(dest[i])];
    append(o, Header{p.x[i], p.y[i], p.id[i], 0});
    s.pack_record(i, record.data());
    o.insert(o.end(), record.begin(), record.end());
  }
  for (std::size_t q = 0; q < k; ++q) {
    append(out[q], static_cast<std::uint64_t>(spring_out[q].size()));
    for (const System::SpringRecord& r : spring_out[q]) append_spring(out[q], r);
  }
  std::vector<std::size_t> from;
  const std::vector<std::byte> arrived = exchange(out, from);
  // The arrivals (in rank order) and their springs.
  std::vector<const std::byte*> arrivals;
  std::vector<System::SpringRecord> springs_in;
  for (std::size_t q = 0; q < k; ++q) {
    const std::byte* at = arrived.data() + from[q];
    if (from[q + 1] == from[q]) continue;
    const auto m = read<std::uint64_t>(at);
    at += sizeof(std::uint64_t);
    for (std::uint64_t r = 0; r < m; ++r, at += stride) arrivals.push_back(at);
    const auto ns = read<std::uint64_t>(at);
    at += sizeof(std::uint64_t);
    for (std::uint64_t r = 0; r < ns; ++r, at += kSpringBytes) springs_in.push_back(read_spring(at));
  }
  // 2. Each rank's particles, kept and arrived, as ghosts to the ranks
  // within reach of them.
  for (auto& o : out) o.clear();
  for (auto& ids : send_ids_) ids.clear();
  std::vector<int> near;
  auto send_ghost = [&](const Header& h, const std::byte* rec) {
    ghost_ranks(s, h.x, h.y, rank_, near);
    for (const int q : near) {
      auto& o = out[static_cast<std::size_t>(q)];
      append(o, h);
      o.insert(o.end(), rec, rec + width);
      send_ids_[static_cast<std::size_t>(q)].push_back(h.id);
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (keep[i] != 1) continue;
    s.pack_record(i, record.data());
    send_ghost(Header{p.x[i], p.y[i], p.id[i], 0}, record.data());
  }
  for (const std::byte* a : arrivals) send_ghost(read<Header>(a), a + sizeof(Header));
  const std::vector<std::byte> ghosts = exchange(out, from);
  // This rank's slots anew: its kept particles, the arrivals, the ghosts.
  std::vector<std::byte> records;
  std::vector<std::uint8_t> ghost_flag;
  records.reserve((arrivals.size() + (ghosts.size() / stride)) * width);
  for (const std::byte* a : arrivals) {
    records.insert(records.end(), a + sizeof(Header), a + stride);
    ghost_flag.push_back(0);
  }
  for (std::size_t q = 0; q < k; ++q) {
    recv_ids_[q].clear();
    for (std::size_t at = from[q]; at < from[q + 1]; at += stride) {
      recv_ids_[q].push_back(read<Header>(ghosts.data() + at).id);
      records.insert(records.end(), ghosts.data() + at + sizeof(Header), ghosts.data() + at + stride);
      ghost_flag.push_back(1);
    }
  }
  s.redistribute(keep, records, ghost_flag, springs_in);
  ++stats.rebuilds;
  stats.owned = 0;
  stats.ghosts = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i) (s.is_ghost(i) ? stats.ghosts : stats.owned) += 1;
}

// New cuts from the particles this rank owns (collective); the work
// measured since the last cut starts again.
void Domain::cut_owned(const System& s, std::span<const float> weight, std::span<const float> shares) {
  const Particles& p = s.particles();
  std::vector<double> x, y;
  std::vector<std::uint32_t> ids;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!s.is_ghost(i)) {
      x.push_back(p.x[i]);
      y.push_back(p.y[i]);
      ids.push_back(p.id[i]);
    }
  partition_.cut(x, y, ids, weight, shares);
  cut_ = true;
  ++stats.cuts;
  busy_ = 0.0;
  builds_since_cut_ = 0;
}

void Domain::adopt(System& s) {
  double rmax = 0.0;
  for (std::size_t k = 0; k < s.shape_count(); ++k) rmax = std::max(rmax, s.shape(static_cast<std::uint32_t>(k)).bounding_radius());
  // A listed pair was within r_i + r_j + skin at the build, and each end
  // has moved less than skin/2 since.
  reach_ = 2.0 * rmax + 2.0 * s.pair_list().skin();
  const Particles& p = s.particles();
  const std::size_t n = p.size();
  cut_owned(s, {}, {});
  // Every rank holds every particle, in the same order: each finds alike
  // who owns what and who holds which ghost, with no message.
  for (auto& ids : send_ids_) ids.clear();
  for (auto& ids : recv_ids_) ids.clear();
  std::vector<std::uint8_t> keep(n, 0);
  std::vector<int> near;
  for (std::size_t i = 0; i < n; ++i) {
    const int owner = partition_.owner(p.x[i], p.y[i]);
    ghost_ranks(s, p.x[i], p.y[i], owner, near);
    if (owner == rank_) {
      keep[i] = 1;
      for (const int q : near) send_ids_[static_cast<std::size_t>(q)].push_back(p.id[i]);
    } else if (std::find(near.begin(), near.end(), rank_) != near.end()) {
      keep[i] = 2;
      recv_ids_[static_cast<std::size_t>(owner)].push_back(p.id[i]);
    }
  }
  s.redistribute(keep, {}, {}, {}, true);
  // The tallies were the whole system's on every rank: rank 0 keeps them
  // (of the stepper's, the counts of particles; the rebuilds and the
  // skipped steps are every rank's).
  if (rank_ != 0) {
    s.set_clocks(s, 0, ContactStats{});
    System::ActivityClock c = s.activity_clock();
    const ActivityStats whole = c.stats;
    c.stats = ActivityStats{};
    c.stats.rebuilds = whole.rebuilds;
    c.stats.skipped_steps = whole.skipped_steps;
    s.set_activity_clock(c);
  }
  stats.owned = stats.ghosts = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i) (s.is_ghost(i) ? stats.ghosts : stats.owned) += 1;
}

// Point to point with the ranks that share ghosts with this one: the
// counts are known from the last hand-over, so no collective is needed.
void Domain::refresh(System& s) {
  Scope busy(*this);
  if (s.params().stepping == Stepping::activity) return refresh_due(s);
  const std::size_t k = static_cast<std::size_t>(ranks_), width = s.record_bytes();
  out_.resize(k);
  in_.resize(k);
  std::vector<MPI_Request> requests;
  for (std::size_t q = 0; q < k; ++q) {
    in_[q].resize(recv_ids_[q].size() * width);
    if (in_[q].empty()) continue;
    if (in_[q].size() > INT_MAX) throw SimulationError("DomainSystem: more than 2 GiB of ghosts from one rank");
    requests.emplace_back();
    MPI_Irecv(in_[q].data(), static_cast<int>(in_[q].size()), MPI_BYTE, static_cast<int>(q), kRefreshTag, comm_,
              &requests.back());
  }
  for (std::size_t q = 0; q < k; ++q) {
    out_[q].resize(send_ids_[q].size() * width);
    if (out_[q].empty()) continue;
    if (out_[q].size() > INT_MAX) throw SimulationError("DomainSystem: more than 2 GiB of ghosts for one rank");
    for (std::size_t m = 0; m < send_ids_[q].size(); ++m) s.pack_record(s.index_of(send_ids_[q][m]), out_[q].data() + m * width);
    requests.emplace_back();
    MPI_Isend(out_[q].data(), static_cast<int>(out_[q].size()), MPI_BYTE, static_cast<int>(q), kRefreshTag, comm_,
              &requests.back());
    stats.bytes_sent += out_[q].size();
    ++stats.messages_sent;
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  for (std::size_t q = 0; q < k; ++q)
    for (std::size_t m = 0; m < recv_ids_[q].size(); ++m) s.unpack_record(s.index_of(recv_ids_[q][m]), in_[q].data() + m * width);
  ++stats.refreshes;
}

// Activity-aware: only the records that changed (System::record_due()),
// each after its place in the list the two ranks share; every rank that
// shares ghosts with this one sends a message, empty or not.
void Domain::refresh_due(System& s) {
  const std::size_t k = static_cast<std::size_t>(ranks_), width = s.record_bytes(), stride = sizeof(std::uint32_t) + width;
  out_.resize(k);
  in_.resize(k);
  std::vector<MPI_Request> requests;
  for (std::size_t q = 0; q < k; ++q) {
    if (send_ids_[q].empty()) continue;
    std::vector<std::byte>& o = out_[q];
    o.clear();
    for (std::size_t m = 0; m < send_ids_[q].size(); ++m) {
      const std::size_t i = s.index_of(send_ids_[q][m]);
      if (!s.record_due(i)) continue;
      append(o, static_cast<std::uint32_t>(m));
      o.resize(o.size() + width);
      s.pack_record(i, o.data() + o.size() - width);
    }
    if (o.size() > INT_MAX) throw SimulationError("DomainSystem: more than 2 GiB of ghosts for one rank");
    requests.emplace_back();
    MPI_Isend(o.data(), static_cast<int>(o.size()), MPI_BYTE, static_cast<int>(q), kRefreshTag, comm_, &requests.back());
    stats.bytes_sent += o.size();
    ++stats.messages_sent;
  }
  for (std::size_t q = 0; q < k; ++q) {
    if (recv_ids_[q].empty()) continue;
    MPI_Status status;
    MPI_Probe(static_cast<int>(q), kRefreshTag, comm_, &status);
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    in_[q].resize(static_cast<std::size_t>(count));
    MPI_Recv(in_[q].data(), count, MPI_BYTE, static_cast<int>(q), kRefreshTag, comm_, MPI_STATUS_IGNORE);
    if (in_[q].size() % stride != 0) throw SimulationError("DomainSystem: a refresh of the wrong length");
    for (std::size_t at = 0; at < in_[q].size(); at += stride) {
      const auto m = read<std::uint32_t>(in_[q].data() + at);
      if (m >= recv_ids_[q].size()) throw SimulationError("DomainSystem: a refresh of a ghost not held here");
      s.unpack_record(s.index_of(recv_ids_[q][m]), in_[q].data() + at + sizeof(std::uint32_t));
    }
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  ++stats.refreshes;
}

// Through the refresh's lists: what this rank sends its ghosts' holders,
// one value per particle in the order they share.
void Domain::share(const System& s, std::vector<std::uint32_t>& value) {
  Scope busy(*this);
  const std::size_t k = static_cast<std::size_t>(ranks_);
  std::vector<std::vector<std::uint32_t>> out(k), in(k);
  std::vector<MPI_Request> requests;
  for (std::size_t q = 0; q < k; ++q) {
    in[q].resize(recv_ids_[q].size());
    if (in[q].empty()) continue;
    requests.emplace_back();
    MPI_Irecv(in[q].data(), static_cast<int>(in[q].size()), MPI_UINT32_T, static_cast<int>(q), kShareTag, comm_,
              &requests.back());
  }
  for (std::size_t q = 0; q < k; ++q) {
    if (send_ids_[q].empty()) continue;
    for (const std::uint32_t id : send_ids_[q]) out[q].push_back(value[s.index_of(id)]);
    requests.emplace_back();
    MPI_Isend(out[q].data(), static_cast<int>(out[q].size()), MPI_UINT32_T, static_cast<int>(q), kShareTag, comm_,
              &requests.back());
    stats.bytes_sent += out[q].size() * sizeof(std::uint32_t);
    ++stats.messages_sent;
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  for (std::size_t q = 0; q < k; ++q)
    for (std::size_t m = 0; m < recv_ids_[q].size(); ++m) value[s.index_of(recv_ids_[q][m])] = in[q][m];
}

}  // namespace polydem::parallel::detail
