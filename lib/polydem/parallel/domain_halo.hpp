// The halo of a System spread over MPI ranks (internal to polydem::parallel:
// domain.cpp implements it, domain_system.cpp drives it): the reductions,
// the hand-over of particles at a list build, the ghosts' refresh after
// each step, and the cuts.
#pragma once

#include "polydem/exec/wait_slice.hpp"
#include "polydem/parallel/agree.hpp"
#include "polydem/parallel/domain.hpp"
#include "polydem/simulation/settings.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace polydem::parallel::detail {

// What travels ahead of each particle's record: its position (the receiver
// finds the particle's ghost ranks from it) and its id.
struct Header {
  double x = 0.0, y = 0.0;  // [m]
  std::uint32_t id = 0, pad = 0;
};

// The largest message a rank sends to gather or hand out whole systems
// [bytes]: MPI's counts and displacements are ints, so more goes in pieces
// of this size, one after another (1 GiB; tests make it small to exercise
// the pieces).
inline std::size_t& message_piece_bytes() {
  static std::size_t bytes = std::size_t{1} << 30;
  return bytes;
}

// The tag of a gather's pieces (DomainSystem::gather_bytes).
inline constexpr int kGatherTag = 7104;

// `bytes` to rank `to`, in pieces (see above); recv_pieces takes them.
inline void send_pieces(const std::byte* bytes, std::size_t size, int to, int tag, MPI_Comm comm, DomainStats& stats) {
  for (std::size_t at = 0; at < size; at += message_piece_bytes()) {
    const int count = static_cast<int>(std::min(message_piece_bytes(), size - at));
    MPI_Send(bytes + at, count, MPI_BYTE, to, tag, comm);
    stats.bytes_sent += static_cast<std::uint64_t>(count);
    ++stats.messages_sent;
  }
}
inline void recv_pieces(std::byte* bytes, std::size_t size, int from, int tag, MPI_Comm comm) {
  for (std::size_t at = 0; at < size; at += message_piece_bytes()) {
    const int count = static_cast<int>(std::min(message_piece_bytes(), size - at));
    MPI_Recv(bytes + at, count, MPI_BYTE, from, tag, comm, MPI_STATUS_IGNORE);
  }
}

template <class T>
inline void append(std::vector<std::byte>& out, const T& v) {
  const auto* b = reinterpret_cast<const std::byte*>(&v);
  out.insert(out.end(), b, b + sizeof(T));
}

template <class T>
inline T read(const std::byte* in) {
  T v;
  std::memcpy(&v, in, sizeof(T));
  return v;
}

// A listed pair's history on the wire: ids a and b, the spring, whether
// it touched, packed field after field (no padding: 17 bytes).
using SpringRecord = System::SpringRecord;
inline constexpr std::size_t kSpringAt = 2 * sizeof(std::uint32_t);             // the spring's offset
inline constexpr std::size_t kTouchingAt = kSpringAt + sizeof(double);           // the flag's offset
inline constexpr std::size_t kSpringBytes = kTouchingAt + sizeof(std::uint8_t);  // one record
static_assert(std::is_same_v<decltype(SpringRecord::a), std::uint32_t> && std::is_same_v<decltype(SpringRecord::b), std::uint32_t> &&
                  std::is_same_v<decltype(SpringRecord::spring), double> &&
                  std::is_same_v<decltype(SpringRecord::touching), std::uint8_t>,
              "the wire layout of a pair's history follows SpringRecord's fields");
inline void append_spring(std::vector<std::byte>& out, const SpringRecord& r) {
  append(out, r.a);
  append(out, r.b);
  append(out, r.spring);
  append(out, r.touching);
}
inline SpringRecord read_spring(const std::byte* in) {
  SpringRecord h;
  h.a = read<std::uint32_t>(in);
  h.b = read<std::uint32_t>(in + sizeof(std::uint32_t));
  h.spring = read<double>(in + kSpringAt);
  h.touching = read<std::uint8_t>(in + kTouchingAt);
  return h;
}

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
  // The constructing thread asks for a short scheduler slice for as long
  // as the Domain lives (DomainParams::wait_slice_us): every exchange, the
  // steps' and the gathers' and samples', waits for other ranks.
  Domain(MPI_Comm comm, const DomainParams& params)
      : params_(params), slice_(params.wait_slice_us), partition_(comm) {
    MPI_Comm_dup(comm, &comm_);
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &ranks_);
    send_ids_.resize(static_cast<std::size_t>(ranks_));
    recv_ids_.resize(static_cast<std::size_t>(ranks_));
  }
  ~Domain() override {
    // A DomainSystem that outlives MPI (a Python object freed after mpi4py
    // finalized MPI at exit) has nothing left to free.
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Comm_free(&comm_);
  }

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
  ExactSum sum(const ExactSum& mine) override {
    Scope busy(*this);
    const auto in = mine.words();
    std::array<std::int64_t, ExactSum::kDigits + 3> all{};
    MPI_Allreduce(in.data(), all.data(), static_cast<int>(in.size()), MPI_INT64_T, MPI_SUM, comm_);
    return ExactSum::from_words(all);
  }
  std::string agree(const std::string& mine) override {
    Scope busy(*this);
    return first_refusal(comm_, mine);
  }

  void rebuild(System& s) override;
  void refresh(System& s) override;
  void refresh_due(System& s);
  // A System whose list is built already (a checkpoint loaded on every
  // rank): each rank keeps its region's particles and the ghosts within
  // reach of them since the list's build, and the list as it is.
  void adopt(System& s);
  void cut_owned(const System& s, std::span<const float> weight, std::span<const float> shares);
  // Each ghost's entry of `value` (one per slot) becomes its owner's.
  void share(const System& s, std::vector<std::uint32_t>& value);

  // The first split (collective): rank r owns the r-th of K equal runs of
  // the slots. Every rank holds the whole system (the others' runs stay as
  // ghosts until the first list build hands them over), or rank 0 holds it
  // and sends each other rank, a part with no particles
  // (System::make_part), its run. Anything else is refused on every rank
  // alike (InvalidArgument).
  // Returns true when rank 0 holds a loaded checkpoint and the others
  // parts: adopt_from_root() then hands the particles out.
  bool first_split(System& s);
  // A checkpoint loaded on rank 0 alone (the others parts with no
  // particles): rank 0 cuts, and sends each rank its region's particles
  // and the ghosts within reach, with their pairs and build positions and
  // the clocks; the list stays as it is (as adopt() with every rank whole).
  void adopt_from_root(System& s);

  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  const DomainParams& params() const { return params_; }
  const exec::WaitSlice& slice() const { return slice_; }
  MPI_Comm comm() const { return comm_; }
  DomainStats stats;

 private:
  // Every rank sends out[q] to rank q and gets what each sent it, in rank
  // order; `from` says where each rank's bytes begin (ranks + 1 entries).
  std::vector<std::byte> exchange(const std::vector<std::vector<std::byte>>& out, std::vector<std::size_t>& from);
  // The ranks other than `owner` whose regions come within reach of (x, y).
  void ghost_ranks(const System& s, double x, double y, int owner, std::vector<int>& out) const;

  DomainParams params_;
  exec::WaitSlice slice_;
  Partition partition_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, ranks_ = 1;
  bool cut_ = false;
  // The refresh: the ids of this rank's particles that rank q holds as
  // ghosts, and of the ghosts rank q sends here, both in the order sent.
  std::vector<std::vector<std::uint32_t>> send_ids_, recv_ids_;
  std::vector<std::vector<std::byte>> out_, in_;  // the refresh's buffers, kept from step to step
  static constexpr int kRefreshTag = 7101, kShareTag = 7102, kSplitTag = 7103;
  double busy_ = 0.0;                    // this rank's own work since the last cut [s]
  Clock::time_point left_ = Clock::now();  // when the halo's last call returned
  std::uint64_t builds_since_cut_ = 0;
  int depth_ = 0;  // Scopes open (a call within a call counts once)
  double reach_ = 0.0;  // the ghosts' reach beyond a region: 2 r_max + skin [m]
};

}  // namespace polydem::parallel::detail
