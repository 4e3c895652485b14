// SystemState: the data of a System, in one place. The particles and
// their shapes, every per-slot array (listed once, in for_each_slot_array(),
// which reordering, checkpoints and the activity permutation all go
// through), the pair list with its springs, the walls' springs, and the
// clocks and tallies of the run. The stages of a step (step.cpp) read and
// write it; it holds no threads and no stepping policy.
#pragma once

#include "polydem/contact/contact_force.hpp"
#include "polydem/geometry/shape.hpp"
#include "polydem/neighbor/pair_list.hpp"
#include "polydem/simulation/settings.hpp"
#include "polydem/state/particles.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <iosfwd>
#include <span>
#include <vector>

namespace polydem {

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
  std::uint32_t deepest_i = 0;  ///< the deepest contact's first particle (slot)
  std::uint32_t deepest_j = 0;  ///< its second particle (slot), or kWall
  static constexpr std::uint32_t kWall = 0xffffffffu;  ///< deepest_j of a wall contact
};

/// Everything a System is: its data, in one place (docs/ENGINE.md).
struct SystemState {
  SystemParams params;                 ///< the settings
  std::vector<Shape> shapes;           ///< registered shapes
  std::vector<double> shape_mass;      ///< per shape [kg]
  std::vector<double> shape_inertia;   ///< per shape [kg m^2]
  /// The particles (mutable: System::particles() brings sleepers up to
  /// date with activity-aware stepping).
  mutable Particles p;
  mutable bool stale = false;          ///< some sleeper's entries in p lag behind time
  std::vector<double> radius;          ///< bounding radius per particle [m]
  std::vector<double> size;            ///< square root of the area per particle [m]
  std::vector<Transform> xf;           ///< per-step transforms (cos/sin once per body, only if needed)
  std::vector<std::uint64_t> xf_stamp; ///< the epoch each transform was computed in
  std::uint64_t xf_epoch = 0;          ///< this step's epoch
  PairList pairs;                      ///< the Verlet list with the springs
  /// Per slot, a bound [m] on how far any point of the particle has moved
  /// since the list was built (move_bound(), brought up to date in each
  /// step's loop over the particles): what the pair list's certificates
  /// (CandidatePair::apart) are compared with.
  std::vector<double> moved;
  std::vector<double> angle0;          ///< per slot, its angle when the list was built [rad]
  std::vector<std::array<double, 4>> wall_spring;  ///< springs against the four walls (walled boxes) [m]
  std::vector<std::uint32_t> slot_of;              ///< id -> slot (kNotHere: held by another process)
  /// Per slot, its place in the order of the slots: slots ascend in key.
  /// A particle's key is its id until the first reorder(), then its cell
  /// (in a grid fixed by the whole system) times 2^32 plus its id, so that
  /// every process that holds a particle sorts it alike and each particle's
  /// forces are summed in the order of its partners' keys however the
  /// system is spread (lib/polydem/parallel).
  std::vector<std::uint64_t> key;
  /// Per slot, 1 for a ghost: a copy of a particle that another process
  /// owns, refreshed from it after every step (System::attach_halo()).
  std::vector<std::uint8_t> ghost;
  std::size_t total = 0;               ///< particles in the whole system (all processes)
  static constexpr std::uint32_t kNotHere = 0xffffffffu;  ///< slot_of of a particle this process does not hold
  ContactStats stats;                  ///< the last pass's tallies
  double time = 0.0;                   ///< [s]
  std::uint64_t steps = 0;             ///< steps taken
  std::uint64_t collisions = 0;        ///< pairs that began touching since the start
  std::uint64_t next_reorder_build = 0;  ///< list build count at which the next reorder is due
  bool prepared = false;               ///< the first step's preparation is done
  double guard_energy = -1.0;          ///< energy + elastic bound at the last check [J]
  double guard_time = 0.0;             ///< its time [s]

  /// What checkpoints do with a per-slot array.
  enum class Kept : std::uint8_t {
    saved,           ///< written and read back, one entry per particle
    saved_or_empty,  ///< the same, or empty while unused (the walls' springs in a periodic box)
    derived,         ///< follows from the shapes or is rebuilt after a load
  };
  /// Every per-slot array, once: f(array, kept) for each, in the order of
  /// the checkpoints. Reordering, save_state, load_state and the activity
  /// permutation all go through it: a new per-particle array is added here
  /// and nowhere else.
  template <class F>
  void for_each_slot_array(F&& f) { visit_slot_arrays(*this, f); }
  /// The same, read only.
  template <class F>
  void for_each_slot_array(F&& f) const { visit_slot_arrays(*this, f); }

  /// The run's clocks and tallies that checkpoints hold, once, in their
  /// order: f(field) for each (save_state and load_state both go through it).
  template <class F>
  void for_each_clock(F&& f) { visit_clocks(*this, f); }
  /// The same, read only.
  template <class F>
  void for_each_clock(F&& f) const { visit_clocks(*this, f); }

  /// Particle i's transform, computed once per step on first use.
  const Transform& transform(std::uint32_t i) {
    if (xf_stamp[i] != xf_epoch) {
      xf[i] = Transform(Vec2(p.x[i], p.y[i]), Rot::from_angle(p.angle[i]));
      xf_stamp[i] = xf_epoch;
    }
    return xf[i];
  }
  /// How far [m] any point of a particle can have moved since the list was
  /// built, given its centroid's move (dx, dy): |dx| + |dy| (>= the move)
  /// plus the bounding radius times the chord of its turn (<= min(|turn|, 2)).
  static double move_bound(double dx, double dy, double radius, double turn) {
    return std::abs(dx) + std::abs(dy) + radius * std::min(std::abs(turn), 2.0);
  }
  /// The same for particle i with centroid move m.
  double move_bound(std::size_t i, const Vec2& m) const { return move_bound(m.x(), m.y(), radius[i], p.angle[i] - angle0[i]); }

 private:
  template <class S, class F>
  static void visit_clocks(S& s, F& f) {
    f(s.prepared);
    f(s.time);
    f(s.steps);
    f(s.collisions);
    f(s.params.dt);
    f(s.guard_energy);
    f(s.guard_time);
    f(s.next_reorder_build);
    f(s.stats);
  }
  template <class S, class F>
  static void visit_slot_arrays(S& s, F& f) {
    for (auto* v : {&s.p.x, &s.p.y, &s.p.angle, &s.p.vx, &s.p.vy, &s.p.omega, &s.p.fx, &s.p.fy, &s.p.torque})
      f(*v, Kept::saved);
    f(s.p.shape, Kept::saved);
    f(s.p.id, Kept::saved);
    f(s.p.image_x, Kept::saved);
    f(s.p.image_y, Kept::saved);
    f(s.wall_spring, Kept::saved_or_empty);
    f(s.key, Kept::derived);    // the slot order itself: a checkpoint's slots are in key order
    f(s.ghost, Kept::derived);  // none in a checkpoint
    for (auto* v : {&s.p.mass, &s.p.inertia, &s.p.inv_mass, &s.p.inv_inertia}) f(*v, Kept::derived);
    for (auto* v : {&s.radius, &s.size, &s.moved, &s.angle0}) f(*v, Kept::derived);
  }
};

}  // namespace polydem
