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
  /// and are woken before they can touch anything (see activity.cpp).
  activity,
};
/// Its name ("brute_force", "activity").
const char* to_string(Stepping s);

/// The stop guards: when a run is stopped with a SimulationError.
struct GuardSettings {
  int interval = 1000;              ///< steps between energy checks (0: never) [steps]
  double energy_tolerance = 1e-3;   ///< allowed relative growth of the energy bound between checks
  /// The same for laws without a potential (the area law, user laws): the
  /// area law is not conservative, and contacts of spinning or glued
  /// polygons can gain a few percent (docs/MODEL.md), so a tighter bound
  /// would stop sound runs; a numerical blow-up grows far faster and is
  /// still caught within a check or two.
  double energy_tolerance_area = 0.05;
  /// Stop when an overlap's depth exceeds this fraction of the smaller
  /// body's size (square root of its area; a wall counts as the larger):
  /// beyond it the contact geometry no longer describes a small
  /// deformation (0: never).
  double max_overlap_fraction = 0.2;
};

/// The neighbour list and the slots' order in memory.
struct NeighbourSettings {
  double skin = 0.0;  ///< Verlet-list skin [m]; 0 rebuilds the list every step
  /// Spatial sorting for cache locality: every `reorder_every` list builds
  /// (and at the start) the particles' slots are put in cell order, so that
  /// neighbours in space are neighbours in memory (0: never) [list builds].
  /// Reordering changes slots, not physics: follow a particle by
  /// Particles::id (System::index_of). It also keeps each thread of a team
  /// on its own part of the box.
  int reorder_every = 16;
  /// Systems of fewer particles fit in cache and are never reordered [particles].
  std::size_t reorder_min_particles = 1024;
};

/// Activity-aware stepping (Stepping::activity).
struct ActivitySettings {
  double skin = 0.0;  ///< its neighbour-list skin [m]; 0: the largest bounding diameter
  /// A sleeping particle wakes when a contact may begin within this many
  /// steps (its earliest possible contact, from a gap lower bound and the
  /// fastest closing speed) [steps].
  int wake_margin_steps = 3;
  /// An awake particle falls asleep only when it has no history (zero
  /// force, the integrator's higher derivatives exactly zero) and no
  /// contact is possible within this many steps [steps].
  int min_sleep_steps = 16;
};

/// Threads. Results never depend on any of these: the same bits on any
/// number of threads, with any shares and either choice of team or one
/// thread. docs/PERFORMANCE.md gives the measurements behind the defaults.
struct ThreadSettings {
  int count = 1;  ///< threads of the team (1 to 1024)
  /// Every this many steps taken by the team, the threads' shares (brute
  /// force: of the particles and of the pair list; activity-aware: of the
  /// awake list) move towards their measured speeds (a shared host's cores
  /// may differ by half); 0 keeps equal shares [steps].
  int balance_every = 64;
  /// Brute force: systems of fewer particles are stepped by one thread (the
  /// team's waits cost more than they save there) [particles].
  std::size_t min_particles = 2000;
  /// Activity-aware: steps with fewer particles awake are taken by one thread [particles].
  std::size_t min_awake = 256;
  /// Whether a team pays is measured, not assumed: steps go in windows of
  /// `window` steps to the team or to one thread, whichever ran faster in
  /// its latest window; the other gets one window after `probe_every`
  /// windows, then after twice as many each time it is still slower (up to
  /// 64 times as many), so that a change of the host is seen (0: always the
  /// team; 1: the two alternate) [windows].
  int probe_every = 16;
  int window = 256;  ///< [steps]
};

/// Everything a System is built with. The physics first (each field with
/// its unit and default, the paper's where it gives one), then the settings
/// of the machinery, by concern.
struct SystemParams {
  Box box = Box::open();            ///< domain and boundary
  ContactModel contact;             ///< force laws and their parameters
  IntegratorKind integrator = IntegratorKind::gear_pc5;  ///< paper: Gear PC5
  double dt = 1e-6;                 ///< time step [s] (paper: 1e-6 s)
  bool rotation = true;             ///< integrate angles and apply torques
  bool allow_unstable_dt = false;   ///< run even when dt exceeds the advised limit
  double peak_speed = 1.0;          ///< largest expected impact speed [m/s] (Hertz stiffness estimate)
  GeometryTolerances tolerances;    ///< narrow-phase tolerances
  /// Brute force (every particle through the integrator at every step) or
  /// activity-aware (a dilute gas mostly in free flight).
  Stepping stepping = Stepping::brute_force;
  GuardSettings guards;             ///< the run's safety checks
  NeighbourSettings neighbours;     ///< the Verlet list and slot reordering
  ActivitySettings activity;        ///< activity-aware stepping
  ThreadSettings threads;           ///< the team of threads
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
