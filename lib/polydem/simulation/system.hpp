// System: N rigid convex bodies in a box, stepped in time with the paper's
// contact forces (section 2, eqs. 1-6).
//
// Build it with SystemParams, add shapes (each with an areal density) and
// particles, then call step(). Every parameter has a unit and a default; the
// defaults are the paper's where it gives one.
#pragma once

#include "polydem/contact/contact_force.hpp"
#include "polydem/contact/contact_model.hpp"
#include "polydem/core/tolerances.hpp"
#include "polydem/exec/executor.hpp"
#include "polydem/geometry/shape.hpp"
#include "polydem/integrate/integrator.hpp"
#include "polydem/integrate/time_step.hpp"
#include "polydem/neighbor/pair_list.hpp"
#include "polydem/state/box.hpp"
#include "polydem/state/particles.hpp"

#include <array>
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace polydem {

/// A run stopped because its state went wrong (NaN, energy growth); the
/// message names the particles, the time and the likely cause.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// How step() advances the particles.
enum class Stepping : std::uint8_t {
  brute_force,  ///< every particle through the integrator at every step
  /// Only particles in or near contact go through the integrator; the
  /// others are in free flight, which is exact (x + v t, angle + omega t),
  /// and are woken before they can touch anything (see system_activity.cpp).
  activity,
};
const char* to_string(Stepping s);

struct SystemParams {
  Box box = Box::open();            ///< domain and boundary
  ContactModel contact;             ///< force laws and their parameters
  IntegratorKind integrator = IntegratorKind::gear_pc5;  ///< paper: Gear PC5
  double dt = 1e-6;                 ///< time step [s] (paper: 1e-6 s)
  bool rotation = true;             ///< integrate angles and apply torques
  double skin = 0.0;                ///< Verlet-list skin [m]; 0 rebuilds the list every step
  bool allow_unstable_dt = false;   ///< run even when dt exceeds the advised limit
  double peak_speed = 1.0;          ///< largest expected impact speed [m/s] (Hertz stiffness estimate)
  GeometryTolerances tolerances;    ///< narrow-phase tolerances
  int guard_interval = 1000;        ///< steps between energy checks (0: never)
  double energy_tolerance = 1e-3;   ///< allowed relative growth of the energy bound between checks
  /// The same for the area law, which has no potential and is not
  /// conservative: contacts of spinning or glued polygons can gain a few
  /// percent (README, Findings: 2.7% for a fast-spinning rectangle), so a
  /// tighter bound would stop sound runs; a numerical blow-up grows far
  /// faster and is still caught within a check or two.
  double energy_tolerance_area = 0.05;
  int threads = 1;                  ///< OpenMP threads; any number gives bit-identical results
  /// Brute force with a team: every this many steps of run() the threads'
  /// shares of the particles and of the pair list are moved towards their
  /// measured speeds (a shared host's vCPUs may differ by half); 0 keeps
  /// equal shares. Results do not depend on the shares [steps].
  int team_balance_every = 64;
  /// Brute force with threads > 1: systems of fewer particles are stepped by
  /// one thread (a team's barriers, two a step, cost more than it saves
  /// there: 0.6-0.7x at N = 1000 on a 2-vCPU machine; bit-identical either
  /// way) [particles].
  std::size_t team_min_particles = 2000;
  /// Whether a team pays is measured, not assumed: in run() (brute force)
  /// and in activity-aware steps with enough particles awake, the steps go
  /// in windows of `team_window` steps to the team or to one thread,
  /// whichever ran faster in its latest window; the other gets one window
  /// after `team_probe_every` windows, then after twice as many each time
  /// it is still slower (up to 64 times as many), so that a change of the
  /// host is seen (0: always the team; 1: the two alternate). On a shared
  /// 2-vCPU host the team ran 0.92x to 1.7x one thread within an hour, and
  /// 0.6x beside another job. Results do not depend on it [windows].
  int team_probe_every = 16;
  int team_window = 256;  ///< [steps]
  /// Stop the run when an overlap's depth exceeds this fraction of the
  /// smaller body's size (square root of its area): beyond it the contact
  /// geometry no longer describes a small deformation (0: never).
  double max_overlap_fraction = 0.2;
  /// Spatial sorting for cache locality: every `reorder_every` Verlet-list
  /// builds (and at the start) the particles' slots are put in cell order,
  /// so that neighbours in space are neighbours in memory (0: never).
  /// Systems of fewer than `reorder_min_particles` fit in cache and are
  /// never reordered. Reordering changes slots, not physics: follow a
  /// particle by Particles::id (System::index_of). It also keeps a team of
  /// threads on its own part of the box (each thread steps a contiguous run
  /// of slots), which matters most to activity-aware stepping, whose awake
  /// particles are otherwise scattered over memory.
  int reorder_every = 16;
  std::size_t reorder_min_particles = 1024;
  /// Activity-aware stepping (a dilute gas mostly in free flight). With
  /// threads > 1, a step with at least `team_min_awake`
  /// particles awake is taken by the team (fewer: serially, where the
  /// team's barriers would cost more than it saves); bit-identical either way.
  Stepping stepping = Stepping::brute_force;
  std::size_t team_min_awake = 256;  ///< [particles]
  /// Its neighbour-list skin [m]; 0: the largest bounding diameter.
  double activity_skin = 0.0;
  /// A sleeping particle wakes when a contact may begin within this many
  /// steps (its earliest possible contact, from a gap lower bound and the
  /// fastest closing speed) [steps].
  int wake_margin_steps = 3;
  /// An awake particle falls asleep only when it has no history (zero force,
  /// the integrator's higher derivatives exactly zero) and no contact is
  /// possible within this many steps [steps].
  int min_sleep_steps = 16;
};

/// What activity-aware stepping did since the start (all zero for brute force).
struct ActivityStats {
  std::size_t awake = 0;             ///< particles awake now
  std::uint64_t wakes = 0;           ///< sleepers woken
  std::uint64_t sleeps = 0;          ///< awake particles put to sleep
  std::uint64_t late_wakes = 0;      ///< woken already touching (a missed contact onset: should stay 0)
  std::uint64_t skipped_steps = 0;   ///< steps with nobody awake, passed over without work
  std::uint64_t rebuilds = 0;        ///< neighbour-list builds
  std::uint64_t bound_checks = 0;    ///< pair gap bounds computed
  double awake_steps = 0.0;          ///< sum over steps of the awake count (cost in particle-steps)
};

/// What the last force pass saw.
struct ContactStats {
  std::size_t candidates = 0;  ///< pairs in the Verlet list
  std::size_t contacts = 0;    ///< pairs that overlap
  std::size_t sliding = 0;     ///< contacts at the Coulomb cap
  std::size_t started = 0;     ///< particle pairs that began touching in this pass (collisions)
  double elastic_bound = 0.0;  ///< sum of elastic force x depth [J]: bounds the stored elastic energy
  /// Stored elastic energy [J] where the normal law has a potential (depth
  /// laws between discs and against walls); NaN for the area law.
  double elastic_energy = 0.0;
  double max_depth_ratio = 0.0;  ///< largest depth / size of the smaller body of a contact
  /// That contact's particles (slots); deepest_j is kWall for a wall.
  std::uint32_t deepest_i = 0, deepest_j = 0;
  static constexpr std::uint32_t kWall = 0xffffffffu;
};

class System {
 public:
  explicit System(const SystemParams& params);
  ~System();
  System(System&&) noexcept;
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
  ///               guard_interval steps (referenced to the start)
  void step();
  /// The threads' current shares of the particles and of the pairs
  /// (brute force; fractions in thread order, see team_balance_every).
  std::vector<double> particle_shares() const { return executor_.particle_share().shares(); }
  std::vector<double> pair_shares() const { return executor_.pair_share().shares(); }
  /// How many steps that a team could take went to the team and to one
  /// thread (SystemParams::team_probe_every).
  const TeamUse& team_use() const { return executor_.use(); }
  /// step() n times; with activity-aware stepping, steps in which nobody is
  /// awake are passed over at the cost of a clock tick; brute force with
  /// threads > 1 keeps its team for many steps (one parallel region until a
  /// guard, the energy check or a reorder needs the serial code), so prefer
  /// run(n) to a loop of step() there. Results are the same either way.
  void run(std::uint64_t steps);
  /// Changes the time step from the next step on [s] (the integrators carry
  /// their history over; the stability limit is checked as at the start).
  void set_dt(double dt);

  /// The particles at time(). With activity-aware stepping the sleepers'
  /// positions are brought up to date here, on demand (exact free flight).
  const Particles& particles() const {
    if (stale_) materialize();
    return p_;
  }
  const ActivityStats& activity_stats() const;
  /// The slot of the particle add_particle labelled `id` (slots change when
  /// the system reorders itself; see SystemParams::reorder_every).
  std::size_t index_of(std::uint32_t id) const;
  /// Reorders the slots in cell order now (step() does it on its own).
  void reorder();
  /// Sets a particle's velocity from outside (forgets integrator history).
  void set_velocity(std::size_t i, const Vec2& v, double omega);
  const Shape& shape(std::uint32_t k) const { return shapes_[k]; }
  std::size_t shape_count() const { return shapes_.size(); }
  const SystemParams& params() const { return params_; }
  const PairList& pair_list() const { return pairs_; }
  const ContactStats& contact_stats() const { return stats_; }
  double time() const { return time_; }
  /// Pair collisions since the start: pairs that began to touch [count].
  std::uint64_t collisions() const { return collisions_; }

  /// Checkpoints: the whole dynamic state (particles, integrator history,
  /// pair list with springs, walls' springs, time, guards), so that a run
  /// restored into a System built with the same parameters and shapes
  /// continues bit-identically. Same build and platform only.
  void save_state(std::ostream& out) const;
  /// Throws InvalidArgument when the data does not fit this System.
  void load_state(std::istream& in);
  std::uint64_t steps() const { return steps_; }

  /// Runs the energy guard now (it also runs every guard_interval steps):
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

 private:
  void prepare();
  void step_stages(Team& team);
  double predict_stages(Team& team);
  void force_stages(Team& team, double worst);
  bool reorder_due() const;
  template <class Normal, class Tangential>
  void force_pass(Team& team, const typename Normal::Params& np, const typename Tangential::Params& tp);
  template <class Normal, class Tangential>
  void wall_pass(const typename Normal::Params& np, const typename Tangential::Params& tp, ContactStats& st,
                 const std::uint32_t* which, std::size_t count);  // which: nullptr for all
  template <class Normal>
  void accumulate(ContactStats& st, const CandidatePair& c, const ContactResult& r);
  template <class Normal>
  static void tally(ContactStats& st, const CandidatePair& c, const ContactResult& r);
  void apply(const CandidatePair& c, const ContactResult& r, std::size_t begin, std::size_t end);
  template <class F>
  void for_own_particles(Team& team, F&& f);
  std::pair<std::size_t, std::size_t> own_particles(Team& team);
  void act_touch(std::uint32_t i);
  void compute_forces(Team& team, bool cleared = false);  // cleared: step_stages() has zeroed the forces
  const Transform& transform(std::uint32_t i);
  void build_pairs();
  void reset_move_bounds();
  void drop_certificates();
  // How far [m] any point of particle i can have moved since the list was
  // built, given its centroid's move m: |m_x| + |m_y| (>= |m|) plus the
  // bounding radius times the chord of its turn since angle0_ (<= min(|turn|, 2)).
  static double move_bound(double dx, double dy, double radius, double turn) {
    return std::abs(dx) + std::abs(dy) + radius * std::min(std::abs(turn), 2.0);
  }
  double move_bound(std::size_t i, const Vec2& m) const {
    return move_bound(m.x(), m.y(), radius_[i], p_.angle[i] - angle0_[i]);
  }
  void check_finite() const;
  std::size_t first_non_finite(std::size_t begin, std::size_t end) const;
  [[noreturn]] void throw_non_finite(std::size_t i) const;
  std::string damping_advice() const;
  template <class Normal, class Tangential>
  bool pair_force(CandidatePair& c, ContactResult& out, const typename Normal::Params& np,
                  const typename Tangential::Params& tp, std::size_t cache_begin = 0,
                  std::size_t cache_end = SIZE_MAX);
  void after_step();
  std::uint64_t team_steps(std::uint64_t n);
  std::uint64_t one_thread_steps(std::uint64_t n);
  bool team_pays() const;
  // Activity-aware stepping (system_activity.cpp).
  struct Activity;
  void activity_prepare();
  double activity_list_skin() const;
  double largest_bounding_radius() const;
  ContactStats no_contacts() const;
  void activity_step();
  void activity_stages(Team& team, double t1);
  void activity_forces(Team& team);
  template <class Normal, class Tangential>
  void activity_force_pass(Team& team, const typename Normal::Params& np, const typename Tangential::Params& tp);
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

  SystemParams params_;
  Executor executor_;  // threads: the team, its shares and its choice
  std::vector<Shape> shapes_;
  std::vector<double> shape_mass_, shape_inertia_;  // per shape [kg], [kg m^2]
  // mutable: particles() brings sleepers up to date (activity-aware stepping).
  mutable Particles p_;
  mutable bool stale_ = false;  // some sleeper's entries in p_ lag behind time_
  std::unique_ptr<Activity> act_;
  std::vector<double> radius_;      // bounding radius per particle
  std::vector<double> size_;        // square root of the area per particle
  std::vector<Transform> xf_;       // per-step transforms (cos/sin once per body, only if needed)
  std::vector<std::uint64_t> xf_stamp_;
  std::uint64_t xf_epoch_ = 0;
  PairList pairs_;
  // The pair list's certificates (CandidatePair::apart) compare these: per
  // slot, a bound [m] on how far any point of the particle has moved since
  // the list was built (move_bound(), brought up to date in each step's loop
  // over the particles), and its angle then [rad].
  std::vector<double> moved_, angle0_;
  struct Touch {  // a touching pair's result, kept by the thread that computed it
    std::size_t k = 0;  // its place in the pair list
    ContactResult r;
  };
  // What each thread of a team keeps during a step (slot 0 when serial),
  // a cache line apart so that the threads never write to the same line.
  // What each thread of a team keeps during a step (slot 0 when serial),
  // a cache line apart so that the threads never write to the same line.
  struct alignas(64) TeamSlot {
    std::vector<Touch> touches;  // touching pairs found, in the order found
    std::size_t candidates = 0;  // pairs looked at by the activity-aware force pass
    std::size_t own_begin = 0, own_end = 0;  // brute force: the slots whose forces this thread sums
    std::size_t first_bad = SIZE_MAX;  // brute force in run(): its first non-finite slot after correct (SIZE_MAX: none)
    double deepest = 0.0;        // brute force: the force pass's deepest overlap (each thread's own copy)
    // Activity-aware: its run of the awake list was finite after this
    // step's correction (stage 6a; check_finite() reads it).
    bool finite = true;
  };
  std::vector<TeamSlot> team_;
  // Activity-aware stepping's current window: its mode, steps left, awake
  // particle-steps and seconds so far.
  bool window_team_ = true;
  int window_left_ = 0;
  double window_work_ = 0.0, window_seconds_ = 0.0;
  std::vector<std::array<double, 4>> wall_spring_;  // springs against the four walls (walled boxes)
  std::unique_ptr<Integrator> integrator_;
  ContactStats stats_;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  std::uint64_t collisions_ = 0;
  std::uint64_t next_reorder_build_ = 0;  // list build count at which the next reorder is due
  std::vector<std::uint32_t> slot_of_;    // id -> slot
  bool prepared_ = false;
  double guard_energy_ = -1.0;      // energy + elastic bound at the last check
  double guard_time_ = 0.0;
};

}  // namespace polydem
