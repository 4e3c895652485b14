// SystemParams: everything a System is built with, with units and
// defaults (the paper's where it gives one), and the statistics types the
// System reports.
#pragma once

#include "polydem/contact/contact_model.hpp"
#include "polydem/core/tolerances.hpp"
#include "polydem/integrate/integrator.hpp"
#include "polydem/state/box.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>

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

}  // namespace polydem
