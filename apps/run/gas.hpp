// Gas: how a CoolingRun advances its system and looks at it. On one
// process the Gas is the System itself. Under mpirun (polydem::parallel)
// rank 0 runs the CoolingRun and its Gas tells the other ranks, which wait
// in serve(), what to do: step together, or send their particles to rank 0,
// where whole() assembles a copy of the whole system, slot for slot the
// System one process would hold, for the samples, snapshots and summary.
// What sums over the particles (totals()) and the samples' clusters and S
// (contacts()) need no gather.
#pragma once

#include "polydem/observe/structure.hpp"
#include "polydem/scene/scene.hpp"
#include "polydem/simulation/system.hpp"

#include <cstdint>
#include <iosfwd>
#include <memory>

namespace polydem::run {

/// A run's system, on one process or spread over MPI ranks (above).
class Gas {
 public:
  /// The whole system on this process.
  explicit Gas(System system) : view_(std::move(system)) {}
  virtual ~Gas() = default;
  Gas(const Gas&) = delete;
  Gas& operator=(const Gas&) = delete;

  /// Steps (over ranks: all of them, together).
  virtual void run(std::uint64_t steps) { view_.run(steps); }
  /// The whole system's kinetic energies [J] and touching pairs now.
  struct Totals {
    double translational = 0.0, rotational = 0.0;
    std::uint64_t contacts = 0;
  };
  /// Them now (over ranks: by reductions, no particle moves; the same bits
  /// as one process's, ExactSum).
  virtual Totals totals() {
    if (view_.steps() == 0) view_.prepare_forces();  // the start's contacts, before a step
    return {view_.translational_energy(), view_.rotational_energy(), view_.contact_stats().contacts};
  }
  /// The clusters' counts and S now (over ranks: joined through the ghosts,
  /// no gather; the same numbers, S to the bit, as one process's).
  virtual ContactSummary contacts(bool clusters, bool nematic) { return summarize_contacts(view_, clusters, nematic); }
  /// The whole system now (over ranks: gathered on rank 0 first).
  virtual const System& whole() { return view_; }
  /// The whole system as of the last whole() (one process: now): its
  /// settings, shapes and particle count never change.
  const System& last() const { return view_; }
  /// The simulated time now [s].
  virtual double time() const { return view_.time(); }
  /// Steps taken so far.
  virtual std::uint64_t steps() const { return view_.steps(); }
  /// Pair collisions so far (over all ranks).
  virtual std::uint64_t collisions() const { return view_.collisions(); }
  /// MPI ranks it is spread over (1: this process alone).
  virtual int ranks() const { return 1; }
  /// Writes the whole system's checkpoint (System::save_state(); over
  /// ranks: gathered on rank 0, in the same format, so that a run
  /// checkpointed on K ranks resumes on any number).
  virtual void save_state(std::ostream& out) { view_.save_state(out); }

 protected:
  System view_;  // one process: the system; over ranks, rank 0's gathered copy
};

/// Whether this polydem-run can spread one system over MPI ranks.
bool ranks_available();
/// Rank 0's Gas over every rank of MPI_COMM_WORLD, for `scene` built as
/// `system` on every rank (the others call serve() with theirs).
std::unique_ptr<Gas> spread_gas(const Scene& scene, System system);
/// The other ranks: steps and sends as rank 0's Gas says, until its run
/// ends; returns the exit code rank 0 gives.
int serve(const Scene& scene, System system);
/// Rank 0, at the end: the other ranks leave serve() with `code`.
void end_ranks(Gas& gas, int code);
/// Rank 0 of a resumed run over ranks: sends the scene to the other ranks
/// (in serve_resumed()) and spreads the loaded System, each rank getting
/// its share of it from rank 0.
std::unique_ptr<Gas> spread_resumed(const Scene& scene, System system);
/// Rank 0, when a resume fails before spread_resumed(): the other ranks
/// leave serve_resumed() with exit code 2.
void cancel_resume();
/// The other ranks of a resumed run: receive the scene, build a part of it
/// without particles (their shares come from rank 0), then serve();
/// returns the exit code rank 0 gives.
int serve_resumed();

}  // namespace polydem::run
