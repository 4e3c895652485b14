// Two-body impacts: run one collision of two bodies from given states and
// measure what restitution tables report.
//
// The pair starts apart in an open box and is stepped until the bodies
// separate after their first contact (or a time limit). With u the relative
// velocity of the two material points at the first contact point (rotation
// included; after the collision the same material points, their arms turned
// with the bodies), and n, t the contact normal and tangent at first contact:
//   e_n = -(u . n after) / (u . n before);
//   e_t = -(u . t after) / (u . t before), NaN for impacts without
//         tangential motion;
//   energy ratio = total kinetic energy (translation + rotation) after / before,
//         in the lab frame and in the centre-of-mass frame.
// Outcomes: rebound; captured (still touching at the time limit: overdamped
// contacts, or a vertex contact creeping apart ever more slowly); missed (no
// contact at all); stopped (a guard of System stopped the run or refused its
// dt: `diagnostic` holds the message).
//
// Contact ends on step boundaries (locate_ends, default on): the damping
// force jumps where a contact begins and ends, and a fixed step that crosses
// such a jump makes the restitution first order in dt, with an error that
// depends on where in the step the jump falls. When an end is less than about
// two steps away, the driver finds it by bisection on trial steps from a
// saved copy of the state (to round-off in time) and takes two equal steps
// that stop just short of it, then (except with Gear, whose rescaled history
// a tiny step would spoil) a tiny step across it. The force evaluations on
// either side of the jump then see the contact state of their own side, and
// velocity Verlet stays second order through damped impacts (the vertex
// validation measures order 2.00). Three extra steps per contact end.
#pragma once

#include "polydem/simulation/system.hpp"

#include <string>
#include <vector>

namespace polydem {

/// One collision to simulate: two bodies, their states, the laws.
struct ImpactSetup {
  SystemParams params;           ///< laws, integrator, dt (the box is made open)
  Shape shape_a = Disc(0.5);     ///< body a
  Shape shape_b = Disc(0.5);     ///< body b
  double density = 1.0;          ///< areal density of both bodies [kg/m^2]
  Pose pose_a;                   ///< a's initial pose (apart from b)
  Pose pose_b;                   ///< b's initial pose
  Vec2 velocity_a = Vec2::Zero();  ///< [m/s]
  Vec2 velocity_b = Vec2::Zero();  ///< [m/s]
  double omega_a = 0.0;          ///< a's angular velocity [rad/s]
  double omega_b = 0.0;          ///< b's angular velocity [rad/s]
  double time_limit = 1.0;       ///< give up after this simulated time [s]
  bool locate_ends = true;       ///< put the contact's onset and end on step boundaries (see above)
  bool record_energy = false;    ///< keep E_T(t)/E_T0 at every step in contact (paper fig. 1b)
};

/// How a collision ended (above).
enum class ImpactOutcome { rebound, captured, missed, stopped };
/// Its name.
const char* to_string(ImpactOutcome o);

/// What one collision gave (see above for the definitions).
struct ImpactResult {
  ImpactOutcome outcome = ImpactOutcome::missed;  ///< rebound, captured, missed or stopped
  double e_n = 0.0;              ///< normal restitution
  double e_t = 0.0;              ///< tangential restitution (NaN without tangential motion)
  double energy_ratio = 1.0;     ///< E_T after / E_T before, in the frame of the setup (the lab)
  /// The same in the centre-of-mass frame (the pair's kinetic energy less
  /// that of its centre of mass): what the collision can dissipate. A pair
  /// that sticks ends near 0 here, not at the lab frame's share of the
  /// centre of mass' motion.
  double energy_ratio_cm = 1.0;
  double duration = 0.0;         ///< time in contact [s], ends located within the step by interpolating the gap
  std::uint64_t steps_in_contact = 0;  ///< steps in contact
  double max_depth = 0.0;        ///< largest overlap depth [m]
  Vec2 normal = Vec2(1, 0);      ///< contact normal at first contact
  double wall_seconds = 0.0;     ///< run time of the simulation
  std::vector<double> trace_time;    ///< with record_energy: t - t_on [s]
  std::vector<double> trace_energy;  ///< with record_energy: E_T/E_T0 at those times
  std::string diagnostic;        ///< why the run stopped (outcome stopped): the guard's message
};

/// Runs the collision (above). Throws InvalidArgument for a bad setup.
ImpactResult simulate_impact(const ImpactSetup& setup);

}  // namespace polydem
