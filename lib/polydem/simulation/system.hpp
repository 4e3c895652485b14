// System: N rigid convex bodies in a box, stepped in time with the paper's
// contact forces (section 2, eqs. 1-6).
//
// Build it with SystemParams, add shapes (each with an areal density) and
// particles, then call step(). Every parameter has a unit and a default; the
// defaults are the paper's where it gives one. Inside, a System is its state
// (SystemState), the stages of a step (step.cpp, read top to bottom), a
// stepper (brute force or activity-aware) and an executor (threads);
// docs/ENGINE.md shows how they fit.
#pragma once

#include "polydem/core/tolerances.hpp"
#include "polydem/exec/executor.hpp"
#include "polydem/geometry/shape.hpp"
#include "polydem/integrate/integrator.hpp"
#include "polydem/integrate/time_step.hpp"
#include "polydem/neighbor/pair_list.hpp"
#include "polydem/state/box.hpp"
#include "polydem/state/particles.hpp"
#include "polydem/simulation/halo.hpp"
#include "polydem/simulation/settings.hpp"
#include "polydem/simulation/system_state.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace polydem {

/// A granular system: shapes, particles, their contacts and the step that
/// moves them (docs/ENGINE.md). Build it from SystemParams, add shapes and
/// particles, then step() or run(). Movable, not copyable.
class System {
 public:
  /// An empty system with these settings (checked: throws InvalidArgument).
  explicit System(const SystemParams& params);
  ~System();
  /// Moves a system (the source is left empty).
  System(System&&) noexcept;
  /// Moves a system (the source is left empty).
  System& operator=(System&&) noexcept;

  /// Registers a shape with its areal density [kg/m^2]; returns its index.
  std::uint32_t add_shape(const Shape& shape, double areal_density);
  /// Adds a particle of a registered shape; returns its index.
  std::size_t add_particle(std::uint32_t shape, const Pose& pose, const Vec2& velocity = Vec2::Zero(),
                           double angular_velocity = 0.0);

  /// One step, in this order:
  ///  1. predict   integrator: positions/velocities (and angles) to t + dt
  ///  2. wrap      periodic boxes: positions back into the box, image counts
  ///  3. neighbours Verlet list rebuilt if a particle moved skin/2 (keeps springs)
  ///  4. forces    narrow phase per listed pair, normal and tangential laws,
  ///               forces and (with rotation) torques; springs advanced
  ///  5. correct   integrator: uses the forces of 4
  ///  6. guards    NaN and overlap depth every step; energy bound every
  ///               guards.interval steps (referenced to the start)
  void step();
  /// The threads' current shares of the particles and of the pairs
  /// (brute force; fractions in thread order, see threads.balance_every).
  std::vector<double> particle_shares() const { return executor_.particle_share().shares(); }
  /// The threads' current shares of the pairs (see particle_shares()): in a
  /// walled box; elsewhere each thread takes its own particles' pairs and
  /// these stay equal.
  std::vector<double> pair_shares() const { return executor_.pair_share().shares(); }
  /// The threads' current shares of the awake list (activity-aware; see
  /// particle_shares()).
  std::vector<double> awake_shares() const { return executor_.awake_share().shares(); }
  /// How many steps that a team could take went to the team and to one
  /// thread (SystemParams::threads.probe_every).
  const TeamUse& team_use() const { return executor_.use(); }
  /// step() n times; with activity-aware stepping, steps in which nobody is
  /// awake are passed over at the cost of a clock tick; brute force with
  /// threads > 1 keeps its team for many steps (one parallel region until a
  /// guard, the energy check or a reorder needs the serial code), so prefer
  /// run(n) to a loop of step() there. Results are the same either way.
  void run(std::uint64_t steps);
  /// The forces and contact tallies of the current state without a step
  /// (the first step computes them anyway, and calling this first changes
  /// no result): contact_stats() then counts the start's touching pairs.
  /// Spread over processes, every process calls it (collective).
  void prepare_forces();
  /// Changes the time step from the next step on [s] (the integrators carry
  /// their history over; the stability limit is checked as at the start).
  void set_dt(double dt);

  /// The particles at time(). With activity-aware stepping the sleepers'
  /// positions are brought up to date here, on demand (exact free flight).
  const Particles& particles() const {
    if (s_.stale) materialize();
    return s_.p;
  }
  /// What activity-aware stepping did so far (zero for brute force).
  const ActivityStats& activity_stats() const;
  /// The slot of the particle add_particle labelled `id` (slots change when
  /// the system reorders itself; see SystemParams::neighbours.reorder_every).
  std::size_t index_of(std::uint32_t id) const;
  /// Reorders the slots in cell order now (step() does it on its own).
  void reorder();
  /// Sets a particle's velocity from outside (forgets integrator history).
  void set_velocity(std::size_t i, const Vec2& v, double omega);
  /// Moves slot i to `pose` from outside [m, rad] (forgets integrator
  /// history; the next step rebuilds what depends on positions). In a
  /// periodic box the position is wrapped into the box and the image counts
  /// restart from that wrap; in a walled box it must lie inside. Throws
  /// InvalidArgument otherwise.
  void set_pose(std::size_t i, const Pose& pose);
  /// Throws what set_pose() would throw for `pose` (InvalidArgument), and
  /// changes nothing: a caller moving many particles checks them all first.
  void check_pose(const Pose& pose) const;
  /// Registered shape k.
  const Shape& shape(std::uint32_t k) const { return s_.shapes[k]; }
  /// The number of registered shapes.
  std::size_t shape_count() const { return s_.shapes.size(); }
  /// The settings (dt as set_dt() left it).
  const SystemParams& params() const { return s_.params; }
  /// The Verlet list (pairs in slot numbers, with their springs).
  const PairList& pair_list() const { return s_.pairs; }
  /// The last step's contact tallies.
  const ContactStats& contact_stats() const { return s_.stats; }
  /// The simulated time since the start [s].
  double time() const { return s_.time; }
  /// Pair collisions since the start: pairs that began to touch [count].
  std::uint64_t collisions() const { return s_.collisions; }

  /// Checkpoints: the whole dynamic state (particles, integrator history,
  /// pair list with springs, walls' springs, time, guards), so that a run
  /// restored into a System built with the same parameters and shapes
  /// continues bit-identically. Same build and platform only.
  void save_state(std::ostream& out) const;
  /// Throws InvalidArgument when the data does not fit this System.
  void load_state(std::istream& in);
  /// Steps taken since the start.
  std::uint64_t steps() const { return s_.steps; }

  /// Runs the energy guard now (it also runs every guards.interval steps):
  /// throws SimulationError if the kinetic energy exceeds its bound since the
  /// last check.
  void check_energy();

  /// Advice from the stiffest contact these shapes and laws can form.
  StepAdvice step_advice() const;

  double translational_energy() const;  ///< sum m v^2 / 2 [J]
  double rotational_energy() const;     ///< sum I omega^2 / 2 [J]
  Vec2 momentum() const;                ///< [kg m/s]
  /// About the origin [kg m^2/s]: orbital plus spin (meaningful in an open box).
  double angular_momentum() const;
  // Spread over processes, these four sum the owned particles of every
  // process (collective: every process calls them).

  // --- One system spread over processes (lib/polydem/parallel,
  // docs/PARALLEL.md). The parallel layer calls these; a program uses
  // polydem::parallel::DomainSystem instead.

  /// Attaches the layer that spreads this System over processes (not owned;
  /// it must outlive the System's steps; nullptr detaches).
  void attach_halo(Halo* halo);
  /// The attached halo (nullptr: the whole system is here).
  Halo* halo() const { return halo_; }
  /// Particles in the whole system, over all processes.
  std::size_t total_particles() const { return s_.total; }
  /// Makes this System, which holds no particle yet and has not stepped,
  /// one process's part of a system of `total` particles spread over
  /// processes: polydem::parallel::DomainSystem fills it with its share of
  /// the particles from the process that holds them all (so that only that
  /// one process ever holds the whole gas). Throws InvalidArgument if it
  /// holds particles, has stepped or is spread already, or if `total` is
  /// not 1 to 2^32 - 1.
  void make_part(std::size_t total);
  /// Whether slot i holds a ghost (a copy of another process's particle).
  bool is_ghost(std::size_t i) const { return s_.ghost[i] != 0; }
  /// Marks slot i a ghost or owned (the first split, before any step).
  void set_ghost(std::size_t i, bool ghost);
  /// The bytes of one slot's record: every value a particle carries from
  /// step to step and from predict to correct (state, key, springs to the
  /// walls, the integrator's history and, with `stepper`, the
  /// activity-aware stepper's state once it is set), the same layout on
  /// every process.
  std::size_t record_bytes(bool stepper = true);
  /// Writes slot i's record (record_bytes(stepper) bytes) to `out`; without
  /// `stepper`, a copy for a System that has not stepped (a sleeper where
  /// it is now).
  void pack_record(std::size_t i, std::byte* out, bool stepper = true);
  /// Overwrites slot i with a record (a ghost's refresh; the id must match).
  void unpack_record(std::size_t i, const std::byte* in);
  /// Whether slot i's record may differ from the copies other processes
  /// hold since the last refresh (always, for brute force; activity-aware,
  /// the particles stepped, woken or put to sleep since, and every one
  /// after a list build).
  bool record_due(std::size_t i) const;
  /// The clocks of `from` (time, steps, dt, the guards' reference, the
  /// next reorder), with these collisions and contact statistics: a copy
  /// of a system spread over processes (DomainSystem::gather()) takes
  /// them from its parts.
  void set_clocks(const System& from, std::uint64_t collisions, const ContactStats& stats);
  /// The clocks (as set_clocks() copies them, with the collisions and the
  /// contact statistics) as bytes: what a part on another process needs of
  /// a loaded checkpoint besides its particles (set_clock_bytes()).
  std::vector<std::byte> clock_bytes() const;
  /// Sets the clocks from another process's clock_bytes() (the same scene
  /// and settings). Throws InvalidArgument if the bytes do not fit.
  void set_clock_bytes(std::span<const std::byte> bytes);
  /// A listed pair's contact history, by the particles' ids.
  struct SpringRecord {
    std::uint32_t a = 0;         ///< one particle's id
    std::uint32_t b = 0;         ///< the other's id
    double spring = 0.0;         ///< the tangential spring [m]
    std::uint8_t touching = 0;   ///< touched at the last force pass
  };
  /// Appends the histories of the listed pairs (with one) that have a
  /// particle in a marked slot.
  void springs_of(std::span<const std::uint8_t> marked, std::vector<SpringRecord>& out) const;
  /// The slots anew: keeps slot i where keep[i] != 0 (1 owned, 2 as a
  /// ghost), appends `records` (record k a ghost where record_ghost[k]),
  /// and sorts all by key; the pair list then carries the springs of the
  /// kept pairs and of `springs` into the build that must follow.
  /// With `keep_list` (no records then) the pair list and its build
  /// positions stay as they are for the kept slots, and no build follows
  /// (a checkpoint's list, split over processes).
  void redistribute(std::span<const std::uint8_t> keep, std::span<const std::byte> records,
                    std::span<const std::uint8_t> record_ghost, std::span<const SpringRecord> springs,
                    bool keep_list = false);
  /// A part that holds no particle takes its share of a checkpoint loaded
  /// on another process: `records` (record_bytes() each, with the
  /// stepper's state when take_stepper_records() was called), which of
  /// them are ghosts, the listed pairs by ids with their histories (those
  /// of particles not here, or of two ghosts, are left out), each record's
  /// position at the list's build [m] and the list's build count. As
  /// redistribute() with keep_list: the list stays as it was, and no
  /// build follows. Throws InvalidArgument if this System holds particles
  /// or the arrays do not fit the records.
  void adopt_records(std::span<const std::byte> records, std::span<const std::uint8_t> record_ghost,
                     std::span<const SpringRecord> pairs, std::span<const double> x0, std::span<const double> y0,
                     std::uint64_t builds);
  /// The activity-aware stepper's clocks and counts, as a copy of a system
  /// spread over processes takes them from its parts.
  struct ActivityClock {
    double list_expiry = 0.0;   ///< when a sleeper may have moved half the skin since the build [s]
    double build_expiry = 0.0;  ///< list_expiry as the last build left it [s]
    ActivityStats stats;        ///< the counts
  };
  /// This process's clock and counts (zeros for brute force).
  ActivityClock activity_clock() const;
  /// Sets them (nothing for brute force).
  void set_activity_clock(const ActivityClock& clock);
  /// Makes the activity-aware stepper's state part of this System's records
  /// (a System that takes a stepped system's particles with it: a
  /// checkpoint's copy); nothing for brute force or once it is set.
  void take_stepper_records();
  /// Appends every listed pair, by the particles' ids, with its history.
  void listed_pairs(std::vector<SpringRecord>& out) const;
  /// Puts a pair list in place without a build: the pairs (by ids; those
  /// of particles not here, or of two ghosts, are left out), each slot's
  /// position at the list's build [m] and the count of builds so far.
  void restore_pair_list(std::span<const SpringRecord> pairs, std::vector<double> x0, std::vector<double> y0,
                         std::uint64_t builds);

 private:
  // The step (step.cpp): preparation, the stage list, the drivers.
  void prepare();
  bool stages(Team& team, double t1);
  Selection own_run(Team& team);
  Selection awake_slice(Team& team);
  std::pair<std::size_t, std::size_t> own_particles(Team& team);
  double wrap_run(Team& team, const Selection& run);
  double wrap_list(Team& team, const Selection& list);
  std::uint64_t team_steps(std::uint64_t n);
  std::uint64_t one_thread_steps(std::uint64_t n);
  bool team_pays() const;
  void activity_step();

  // Stages 4-5, the contacts (contact_pass.cpp).
  void compute_forces(Team& team, bool aware);
  template <class Normal, class Tangential>
  void contacts(Team& team, bool aware, const typename Normal::Params& np, const typename Tangential::Params& tp);
  template <class Normal, class Tangential>
  void owned_contacts(Team& team, bool aware, const typename Normal::Params& np, const typename Tangential::Params& tp);
  template <class Normal, class Tangential>
  bool pair_force(CandidatePair& c, ContactResult& out, const typename Normal::Params& np,
                  const typename Tangential::Params& tp, std::size_t cache_begin = 0,
                  std::size_t cache_end = SIZE_MAX);
  template <class Normal, class Tangential>
  void wall_pass(const typename Normal::Params& np, const typename Tangential::Params& tp, ContactStats& st,
                 const std::uint32_t* which, std::size_t count);  // which: nullptr for all
  template <class Normal>
  static void tally(ContactStats& st, const CandidatePair& c, const ContactResult& r);
  void apply(const CandidatePair& c, const ContactResult& r, std::size_t begin, std::size_t end);
  struct PairForce;
  void add_forces(const PairForce& f, std::size_t begin, std::size_t end, std::uint8_t* touching);
  ContactStats no_contacts() const;

  // Stage 7, the guards (guards.cpp).
  void after_step();
  void check_finite() const;
  std::size_t first_non_finite(std::size_t begin, std::size_t end) const;
  [[noreturn]] void throw_non_finite(std::size_t i) const;
  std::string damping_advice(const std::string& lead) const;  // `lead` + the clause, or empty

  // The state as a whole (system_state.cpp).
  bool reorder_due() const;
  void permute_all(std::span<const std::uint32_t> order);
  void derive_from_shape(std::size_t k);
  std::vector<CandidatePair> pairs_here(std::span<const SpringRecord> records) const;
  double owned_sum(double local) const;
  double owned_sum(const ExactSum& local) const;
  double owned_max(double local) const;
  std::string agreed(const std::string& mine) const { return halo_ ? halo_->agree(mine) : mine; }
  void local_guards();
  template <class F>
  void for_each_moving_array(F&& f, bool stepper = true);
  void build_pairs();
  void reset_move_bounds();
  void drop_certificates();
  double largest_bounding_radius() const;

  // The activity-aware stepper (activity.cpp).
  struct Activity;
  template <class F>
  static std::size_t for_awake_pairs(const Activity& a, std::vector<CandidatePair>& list, std::size_t k0,
                                     std::size_t k1, F&& f);
  void activity_prepare();
  double activity_list_skin() const;
  void settle(Team& team, const Selection& mine);
  void activity_rebuild(double t);
  void activity_schedule(double t);
  void activity_sleep(std::uint32_t i, double t, double earliest);
  void activity_wake(std::uint32_t i, double t, std::uint32_t by);
  struct PairGap {
    double gap = 0.0, speed = 0.0;  // [m], [m/s]
  };
  PairGap pair_gap(std::uint32_t i, std::uint32_t j, double t);
  double pair_contact_time(std::uint32_t i, std::uint32_t j, double t);
  void activity_check_sleepers(std::uint32_t i, double t);
  double wall_contact_time(std::uint32_t i, double t) const;
  void activity_save(std::ostream& out) const;
  void activity_load(std::istream& in);
  void materialize() const;
  void materialize_at(double t) const;
  void fly(std::uint32_t i, double t) const;
  Pose pose_at(std::uint32_t k, double t) const;
  void activity_merge_woken();
  void activity_permute(std::span<const std::uint32_t> order);
  void activity_ghosts_changed();
  void activity_reslot();
  void activity_relist();
  std::size_t owned_awake() const;
  void halo_refresh();

  SystemState s_;      // the particles, shapes, pair list and clocks
  Executor executor_;  // threads: the team, its shares and its choice
  std::unique_ptr<Activity> act_;
  struct Touch {  // a touching pair's result, kept by the thread that computed it
    std::size_t k = 0;  // its place in the pair list
    ContactResult r;
  };
  // A touching pair's force on j (-force on i) and torques [N, N m], kept
  // for adding later (owned_contacts(): held by a thread after the first,
  // or handed over to the later thread that sums j).
  struct PairForce {
    std::uint32_t i = 0, j = 0;
    double fx = 0.0, fy = 0.0, torque_i = 0.0, torque_j = 0.0;
  };
  // What each thread of a team keeps during a step (slot 0 when serial),
  // a cache line apart so that the threads never write to the same line.
  struct alignas(64) TeamSlot {
    std::vector<Touch> touches;  // walled boxes: touching pairs found, in the order found
    // Without walls: the touching pairs whose j a later thread sums, and (a
    // thread after the first) its own results and each one's elastic bound
    // and energy, all in list order; its statistics (their sums of bounds
    // are not used: thread 0 adds `bounds` in order).
    std::vector<PairForce> handoff, held;
    std::vector<double> bounds;
    ContactStats partial;
    std::size_t candidates = 0;  // pairs this thread looked at in the contacts stage
    std::size_t own_begin = 0, own_end = 0;  // brute force: the slots whose forces this thread sums
    std::size_t first_bad = SIZE_MAX;  // brute force in run(): its first non-finite slot after correct (SIZE_MAX: none)
    double deepest = 0.0;        // the force pass's deepest overlap (each thread's own copy; brute force's team reads it)
    // Activity-aware: its run of the awake list was finite after this
    // step's correction (stage 6a; check_finite() reads it).
    bool finite = true;
  };
  std::vector<TeamSlot> team_;
  std::unique_ptr<Integrator> integrator_;
  Halo* halo_ = nullptr;  // the other processes (none: the whole system is here)
  double halo_worst_ = 0.0;  // stage 3's largest move over the processes, for every thread
};

}  // namespace polydem
