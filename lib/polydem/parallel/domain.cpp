// The halo of a System spread over MPI ranks: the reductions, the hand-over
// of particles at a list build, and the ghosts' refresh after each step.
#include "polydem/parallel/domain.hpp"

#include "polydem/core/error.hpp"
#include "polydem/simulation/state_hash.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstring>
#include <numeric>

namespace polydem::parallel {

namespace {

// What travels ahead of each particle's record: its position (the receiver
// finds the particle's ghost ranks from it) and its id.
struct Header {
  double x = 0.0, y = 0.0;  // [m]
  std::uint32_t id = 0, pad = 0;
};

template <class T>
void append(std::vector<std::byte>& out, const T& v) {
  const auto* b = reinterpret_cast<const std::byte*>(&v);
  out.insert(out.end(), b, b + sizeof(T));
}

template <class T>
T read(const std::byte* in) {
  T v;
  std::memcpy(&v, in, sizeof(T));
  return v;
}

}  // namespace

class Domain final : public Halo {
  // The seconds between the halo's calls are this rank's own work; a
  // Scope marks a call (the exchanges and the waits for other ranks).
  using Clock = std::chrono::steady_clock;
  struct Scope {
    explicit Scope(Domain& d) : d_(d) {
      if (d_.depth_++ == 0) d_.busy_ += std::chrono::duration<double>(Clock::now() - d_.left_).count();
    }
    ~Scope() {
      if (--d_.depth_ == 0) d_.left_ = Clock::now();
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;
    Domain& d_;
  };

 public:
  Domain(MPI_Comm comm, const DomainParams& params) : params_(params), partition_(comm) {
    MPI_Comm_dup(comm, &comm_);
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &ranks_);
    send_ids_.resize(static_cast<std::size_t>(ranks_));
    recv_ids_.resize(static_cast<std::size_t>(ranks_));
  }
  ~Domain() override { MPI_Comm_free(&comm_); }

  double max(double mine) override {
    Scope busy(*this);
    double all = 0.0;
    MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE, MPI_MAX, comm_);
    return all;
  }
  // Gathered and added in rank order, so that every rank gets the same bits.
  double sum(double mine) override {
    Scope busy(*this);
    std::vector<double> all(static_cast<std::size_t>(ranks_));
    MPI_Allgather(&mine, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, comm_);
    double s = 0.0;
    for (double v : all) s += v;
    return s;
  }
  std::uint64_t sum(std::uint64_t mine) override {
    Scope busy(*this);
    unsigned long long in = mine, all = 0;
    MPI_Allreduce(&in, &all, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm_);
    return all;
  }
  std::string agree(const std::string& mine) override {
    Scope busy(*this);
    int first = mine.empty() ? INT_MAX : rank_, lowest = INT_MAX;
    MPI_Allreduce(&first, &lowest, 1, MPI_INT, MPI_MIN, comm_);
    if (lowest == INT_MAX) return "";
    int length = static_cast<int>(mine.size());
    MPI_Bcast(&length, 1, MPI_INT, lowest, comm_);
    std::string text = rank_ == lowest ? mine : std::string(static_cast<std::size_t>(length), ' ');
    MPI_Bcast(text.data(), length, MPI_CHAR, lowest, comm_);
    return text;
  }

  void rebuild(System& s) override;
  void refresh(System& s) override;
  // A System whose list is built already (a checkpoint loaded on every
  // rank): each rank keeps its region's particles and the ghosts within
  // reach of them since the list's build, and the list as it is.
  void adopt(System& s);
  void cut_owned(const System& s, std::span<const float> weight, std::span<const float> shares);

  // The first split: rank r owns the r-th of K equal runs of the slots and
  // treats the rest as ghosts until the first list build hands them over.
  void first_split(System& s) {
    const std::size_t n = s.particles().size(), k = static_cast<std::size_t>(ranks_), r = static_cast<std::size_t>(rank_);
    for (std::size_t i = 0; i < n; ++i) s.set_ghost(i, !(i >= n * r / k && i < n * (r + 1) / k));
  }

  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  MPI_Comm comm() const { return comm_; }
  DomainStats stats;

 private:
  // Every rank sends out[q] to rank q and gets what each sent it, in rank
  // order; `from` says where each rank's bytes begin (ranks + 1 entries).
  std::vector<std::byte> exchange(const std::vector<std::vector<std::byte>>& out, std::vector<std::size_t>& from);
  // The ranks other than `owner` whose regions come within reach of (x, y).
  void ghost_ranks(const System& s, double x, double y, int owner, std::vector<int>& out) const;

  DomainParams params_;
  Partition partition_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, ranks_ = 1;
  bool cut_ = false;
  // The refresh: the ids of this rank's particles that rank q holds as
  // ghosts, and of the ghosts rank q sends here, both in the order sent.
  std::vector<std::vector<std::uint32_t>> send_ids_, recv_ids_;
  std::vector<std::vector<std::byte>> out_, in_;  // the refresh's buffers, kept from step to step
  static constexpr int kRefreshTag = 7101;
  double busy_ = 0.0;                    // this rank's own work since the last cut [s]
  Clock::time_point left_ = Clock::now();  // when the halo's last call returned
  std::uint64_t builds_since_cut_ = 0;
  int depth_ = 0;  // Scopes open (a call within a call counts once)
  double reach_ = 0.0;  // the ghosts' reach beyond a region: 2 r_max + skin [m]
};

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
    for (const System::SpringRecord& r : spring_out[q]) {
      append(out[q], r.a);
      append(out[q], r.b);
      append(out[q], r.spring);
      append(out[q], r.touching);
    }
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
    for (std::uint64_t r = 0; r < ns; ++r) {
      System::SpringRecord h;
      h.a = read<std::uint32_t>(at);
      h.b = read<std::uint32_t>(at + 4);
      h.spring = read<double>(at + 8);
      h.touching = read<std::uint8_t>(at + 16);
      at += 17;
      springs_in.push_back(h);
    }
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
  // The tallies were the whole system's on every rank: rank 0 keeps them.
  if (rank_ != 0) s.set_clocks(s, 0, ContactStats{});
  stats.owned = stats.ghosts = 0;
  for (std::size_t i = 0; i < s.particles().size(); ++i) (s.is_ghost(i) ? stats.ghosts : stats.owned) += 1;
}

// Point to point with the ranks that share ghosts with this one: the
// counts are known from the last hand-over, so no collective is needed.
void Domain::refresh(System& s) {
  Scope busy(*this);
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

DomainSystem::DomainSystem(System whole, MPI_Comm comm, const DomainParams& params)
    : domain_(std::make_unique<Domain>(comm, params)), system_(std::move(whole)) {
  require(params.rebalance_every >= 0, "DomainParams", "rebalance_every must be >= 0 list builds (0: by imbalance only)");
  require(std::isfinite(params.imbalance_limit) && (params.imbalance_limit == 0.0 || params.imbalance_limit >= 1.0),
          "DomainParams", "imbalance_limit must be 0 (off) or >= 1");
  require(system_.params().stepping == Stepping::brute_force, "DomainSystem",
          "stepping = \"activity\" does not run over MPI ranks yet; use stepping = \"brute_force\"");
  domain_->first_split(system_);
  system_.attach_halo(domain_.get());
  if (system_.pair_list().builds() > 0) domain_->adopt(system_);  // a checkpoint, loaded on every rank
}

DomainSystem::~DomainSystem() { system_.attach_halo(nullptr); }

void DomainSystem::run(std::uint64_t steps) { system_.run(steps); }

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
  if (mine.size() > INT_MAX) throw SimulationError("DomainSystem: more than 2 GiB to gather from one rank");
  const int k = domain_->ranks();
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(static_cast<std::size_t>(k)), at(static_cast<std::size_t>(k));
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, domain_->comm());
  std::vector<std::byte> all;
  if (domain_->rank() == 0) {
    std::partial_sum(counts.begin(), counts.end() - 1, at.begin() + 1);
    const long long total = static_cast<long long>(at.back()) + counts.back();
    if (total > INT_MAX) throw SimulationError("DomainSystem: more than 2 GiB to gather on rank 0");
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(mine.data(), count, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE, 0, domain_->comm());
  return all;
}

ContactStats DomainSystem::stats_over_ranks() {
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

void DomainSystem::gather(System& view) {
  const Particles& p = system_.particles();
  const std::size_t width = system_.record_bytes();
  std::vector<std::byte> mine;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (system_.is_ghost(i)) continue;
    mine.resize(mine.size() + width);
    system_.pack_record(i, mine.data() + mine.size() - width);
  }
  const std::vector<std::byte> all = gather_bytes(mine);
  const ContactStats st = stats_over_ranks();
  const std::uint64_t collisions = this->collisions();
  if (domain_->rank() != 0) return;
  if (view.record_bytes() != width || all.size() != width * system_.total_particles())
    throw SimulationError("DomainSystem::gather: the view is not a System of the same scene, or particles were lost");
  const std::vector<std::uint8_t> drop(view.particles().size(), 0), owned(system_.total_particles(), 0);
  view.redistribute(drop, all, owned, {});
  view.set_clocks(system_, collisions, st);
}

void DomainSystem::save_state(System& view, std::ostream& out) {
  // Rank 0 gathers every rank's particles (records with their build
  // positions) and the pairs whose first particle each rank owns (so every
  // pair comes once), and writes the checkpoint of `view` made whole.
  const Particles& p = system_.particles();
  const std::size_t width = system_.record_bytes();
  std::vector<std::byte> mine;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (system_.is_ghost(i)) continue;
    mine.resize(mine.size() + width);
    system_.pack_record(i, mine.data() + mine.size() - width);
    append(mine, system_.pair_list().build_x()[i]);
    append(mine, system_.pair_list().build_y()[i]);
    append(mine, p.id[i]);
  }
  std::vector<std::byte> pairs;
  for (const CandidatePair& c : system_.pair_list().pairs()) {
    if (system_.is_ghost(c.i)) continue;
    append(pairs, p.id[c.i]);
    append(pairs, p.id[c.j]);
    append(pairs, c.spring);
    append(pairs, static_cast<std::uint8_t>(c.in_contact));
  }
  const std::vector<std::byte> all = gather_bytes(mine);
  const std::vector<std::byte> all_pairs = gather_bytes(pairs);
  const ContactStats st = stats_over_ranks();
  const std::uint64_t collisions = this->collisions();
  if (domain_->rank() != 0) return;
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
  for (std::size_t at = 0; at + 17 <= all_pairs.size(); at += 17) {
    System::SpringRecord h;
    h.a = read<std::uint32_t>(all_pairs.data() + at);
    h.b = read<std::uint32_t>(all_pairs.data() + at + 4);
    h.spring = read<double>(all_pairs.data() + at + 8);
    h.touching = read<std::uint8_t>(all_pairs.data() + at + 16);
    histories.push_back(h);
  }
  view.restore_pair_list(histories, std::move(x0), std::move(y0), system_.pair_list().builds());
  view.set_clocks(system_, collisions, st);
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
