// DomainSystem: one System spread over the ranks of an MPI communicator by
// domain decomposition (docs/PARALLEL.md). Each rank owns the particles in
// its region of the plane (Zoltan's recursive coordinate bisection,
// Partition) and holds ghosts, copies of the other ranks' particles within
// reach of its region (two bounding radii plus the skin, periodic images
// included). At each list build particles move to their new owners (with
// their integrator history and their pairs' springs) and the ghosts are
// fetched anew; after every step each ghost is overwritten with its
// owner's state. Every rank steps its particles and ghosts with the same
// stages as one process, and every particle's forces are summed in the
// order of its partners' keys whatever the split, so the state is the same
// bit for bit on any number of ranks and threads, rebalances included.
//
// Every member is collective (all ranks call it, in the same order) unless
// it says otherwise. Both steppers: activity-aware stepping decides who
// sleeps and wakes from the state each step leaves, each rank for its own
// particles, and the ghosts carry the decisions (docs/PARALLEL.md).
#pragma once

#include "polydem/observe/structure.hpp"
#include "polydem/parallel/partition.hpp"
#include "polydem/simulation/system.hpp"

#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <vector>

namespace polydem::parallel {

/// How a DomainSystem splits the system and keeps it balanced.
struct DomainParams {
  /// New cuts every this many list builds (0: only by imbalance_limit).
  int rebalance_every = 0;
  /// New cuts at a list build once the largest rank owns more than this
  /// many times the mean number of particles (0: never by imbalance).
  double imbalance_limit = 1.25;
  /// New cuts at a list build once the busiest rank's measured work (its
  /// seconds outside the exchanges since the last cut) exceeds the mean by
  /// this factor: the cuts then weigh each particle by 1 + its contacts
  /// and give each rank a share of that weight in proportion to its
  /// measured speed (0: never by work).
  double work_imbalance_limit = 1.1;
  /// The thread that makes the DomainSystem asks Linux (6.12 or later,
  /// EEVDF) for a scheduler slice of this many microseconds while it lives,
  /// and gets the old one back after (another thread calling run() asks for
  /// its own while it runs) [us] (0: leave the system's; otherwise 100 to
  /// 100000). A rank that waits for another's message at every step then
  /// runs as soon as the message comes instead of after another program's
  /// slice: on 2 cores beside two busy programs, a step's exchanges took
  /// 0.4-1.0 ms with 100 us against 4.6-5 ms with the system's
  /// (docs/PARALLEL.md).
  /// Alone on its cores a rank is not affected; older kernels ignore it.
  double wait_slice_us = 100.0;
};

/// This rank's counts (not collective; DomainSystem::stats()).
struct DomainStats {
  std::size_t owned = 0;          ///< particles this rank owns
  std::size_t ghosts = 0;         ///< ghosts it holds
  std::uint64_t rebuilds = 0;     ///< list builds with particles handed over
  std::uint64_t cuts = 0;         ///< partitions computed (the first split included)
  std::uint64_t work_cuts = 0;    ///< of those, by measured work
  double work_imbalance = 1.0;    ///< the busiest rank's work over the mean at the last list build (1: even)
  std::uint64_t refreshes = 0;    ///< ghost refreshes (one per step)
  std::uint64_t bytes_sent = 0;   ///< to other ranks since the start [bytes]
  std::uint64_t messages_sent = 0;  ///< to other ranks since the start (one per rank and exchange with data)
};

namespace detail {
class Domain;
}

/// One System over the ranks of a communicator (above).
class DomainSystem {
 public:
  /// Spreads a system over the ranks of `comm`. Either rank 0's `system`
  /// holds the whole system (built, or a checkpoint loaded) and every
  /// other rank's is a part of it without particles (System::make_part,
  /// build_system_part: the same settings and shapes), and rank 0 hands
  /// each rank its share (so no other rank ever holds the whole); or every
  /// rank's holds the whole system alike (same particles, same settings: a
  /// scene built from the same file and seed, or the same checkpoint
  /// loaded on every rank). The state is the same either way. Anything
  /// else (parts of other counts, parts on every rank, a rank with other
  /// shapes, records or dt) throws InvalidArgument on every rank alike.
  DomainSystem(System system, MPI_Comm comm, const DomainParams& params = {});
  ~DomainSystem();
  DomainSystem(const DomainSystem&) = delete;
  DomainSystem& operator=(const DomainSystem&) = delete;

  /// Steps, as System::run (a guard that stops one rank stops all with the
  /// same SimulationError).
  void run(std::uint64_t steps);
  /// System::prepare_forces() over the ranks (collective).
  void prepare_forces() { system_.prepare_forces(); }
  /// This rank's part: its owned particles and its ghosts
  /// (System::is_ghost()). Its sums (energies, momentum) are collective
  /// and cover the whole system.
  System& local() { return system_; }
  /// This rank's part (see above).
  const System& local() const { return system_; }
  /// The state hash of the whole system (polydem::state_hash() of the same
  /// system on one process gives the same number).
  std::uint64_t state_hash();
  /// The whole system on rank 0: `view`, a System built like the one
  /// given to the constructor (same scene), becomes it, slot for slot as
  /// one process would hold it (its energies are one process's to the
  /// bit), with the clocks and the contact counts of all ranks; the other
  /// ranks' `view` is left alone.
  void gather(System& view);
  /// Writes, on rank 0, the checkpoint of the whole system
  /// (System::save_state()'s format; `view` a System of the same scene
  /// becomes the whole system first): loaded into a System on one process,
  /// or on every rank of another DomainSystem of any size, it continues as
  /// this one would. Other ranks write nothing.
  void save_state(System& view, std::ostream& out);
  /// The clusters' counts and S of the whole system now, without a gather
  /// (collective; every rank gets the result): each rank finds the
  /// contacts of its particles and its ghosts, labels its clusters by their
  /// lowest id and joins the labels across the borders through the ghosts;
  /// rank 0 adds up the sizes. The same numbers, S to the bit, as
  /// summarize_contacts() of the same system on one process (what is not
  /// asked for is left at zero and not computed).
  ContactSummary contact_summary(bool clusters = true, bool nematic = true);
  /// Pair collisions since the start, over all ranks.
  std::uint64_t collisions();
  /// The contact counts over all ranks (a pair two ranks hold counted
  /// once; the deepest pair's indices are not kept).
  ContactStats contact_stats();
  /// What activity-aware stepping did so far, over all ranks (zeros for
  /// brute force).
  ActivityStats activity_stats();
  /// The largest rank's owned particles over the mean.
  double imbalance();
  /// This rank's counts (not collective).
  DomainStats stats() const;
  /// This rank's place in the communicator (not collective).
  int rank() const;
  /// The number of ranks (not collective).
  int ranks() const;

 private:
  std::vector<std::byte> owned_records(bool with_build, bool stepper);
  System::ActivityClock activity_clock();
  bool stepper_set();
  std::vector<std::byte> gather_bytes(const std::vector<std::byte>& mine);
  std::unique_ptr<detail::Domain> domain_;  // declared first: the System's halo outlives it
  System system_;
};

}  // namespace polydem::parallel
