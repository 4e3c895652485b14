// Time-step advice from the stiffest contact a scene can form, per scheme.
//
// A contact is a damped oscillator m_eff x'' = -k x - m_eff gamma x'. Its
// fastest rate is omega0 = sqrt(k / m_eff) when underdamped and
// gamma/2 + sqrt(gamma^2/4 - omega0^2) (about gamma) when overdamped; an
// explicit step must resolve it, and dt above 0.5 / rate is refused unless
// told otherwise.
//
// What dt = "auto" gives depends on the scheme (its StepRule): the
// collision time over the scheme's steps per collision, and at most its
// damped step over gamma. The numbers come from the time-step study of the
// strongly damped gas (docs/TIME_STEP.md), whose reference is every scheme
// at t_c/200, and from each scheme's stability on a damped mode
// (x = lambda dt for v' = -lambda v): Gear PC5 turns unstable at
// x = 0.164, velocity Verlet (the force at the extrapolated velocity) at
// x = 1, semi-implicit Euler at x = 2. One contact off the particles'
// centres damps at up to (1 + m r^2 / I) gamma_N (lever arms: 4 for a
// rectangle) and a particle pressed by several neighbours in a cluster
// faster still, so the damped step keeps gamma dt a factor of about 6 below
// the scheme's limit.
#pragma once

#include "polydem/integrate/integrator.hpp"

#include <string>

namespace polydem {

/// Gear PC5's damped step: its advised step never exceeds kDampedStep / gamma.
inline constexpr double kDampedStep = 0.025;

/// What dt = "auto" gives for one scheme.
struct StepRule {
  double steps_per_collision = 50.0;  ///< the advised dt is the collision time over this
  double damped_step = kDampedStep;   ///< ... and at most this over the damping rate gamma
  double damped_limit = 0.16;         ///< the scheme's stability limit on lambda dt for a damped mode (just below Gear's 0.164)
  double damped_hint = 0.018;         ///< above this gamma dt a guard's message names the damping as a likely cause
};

/// The rule of a scheme: Gear PC5 t_c/50 and gamma dt <= 0.025 (the paper's
/// step); velocity Verlet t_c/20 and gamma dt <= 0.15; semi-implicit Euler
/// t_c/100 and gamma dt <= 0.3 (docs/TIME_STEP.md says what each buys).
StepRule step_rule(IntegratorKind kind);

/// A time step advised for the stiffest contact, and the largest allowed.
struct StepAdvice {
  double stiffness = 0.0;       ///< stiffest contact's k [N/m]
  double effective_mass = 0.0;  ///< lightest pair's m_eff [kg]
  double damping = 0.0;         ///< its damping rate gamma [1/s]
  double rate = 0.0;            ///< fastest contact rate [1/s]
  double collision_time = 0.0;  ///< pi / rate [s] (the half period for light damping)
  double recommended_dt = 0.0;  ///< by the scheme's rule: min(collision_time / steps, damped_step / gamma) [s]
  double limit_dt = 0.0;        ///< 0.5 / rate [s]: larger steps are refused
  std::string stiffest;         ///< which contact, in words
};

/// Advice for one contact of stiffness k [N/m], effective mass [kg] and
/// damping rate gamma [1/s], by the rule of `scheme` (Gear PC5 unless told).
StepAdvice advise_step(double k, double m_eff, double gamma, const std::string& what,
                       IntegratorKind scheme = IntegratorKind::gear_pc5);

/// The same advice with its recommended step by another scheme's rule.
StepAdvice for_scheme(StepAdvice advice, IntegratorKind scheme);

}  // namespace polydem
