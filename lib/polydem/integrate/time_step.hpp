// Time-step advice from the stiffest contact a scene can form.
//
// A contact is a damped oscillator m_eff x'' = -k x - m_eff gamma x'. Its
// fastest rate is omega0 = sqrt(k / m_eff) when underdamped and
// gamma/2 + sqrt(gamma^2/4 - omega0^2) (about gamma) when overdamped; an
// explicit step must resolve it. polydem recommends dt = pi / (50 rate),
// and at most 0.025 / gamma, which for light damping is the collision time
// t_c / 50 (the paper's
// 1e-6 s for t_c ~ 1e-3 s is about t_c / 1000), and refuses dt above
// 0.5 / rate unless told otherwise: beyond it Gear PC5, whose stability
// interval is the shortest of the three schemes, loses accuracy fast and
// soon diverges.
#pragma once

#include <string>

namespace polydem {

/// The advised step never exceeds kDampedStep / gamma (strong damping).
inline constexpr double kDampedStep = 0.025;

/// A time step advised for the stiffest contact, and the largest allowed.
struct StepAdvice {
  double stiffness = 0.0;       ///< stiffest contact's k [N/m]
  double effective_mass = 0.0;  ///< lightest pair's m_eff [kg]
  double rate = 0.0;            ///< fastest contact rate [1/s]
  double collision_time = 0.0;  ///< pi / rate [s] (the half period for light damping)
  double recommended_dt = 0.0;  ///< min(collision_time / 50, kDampedStep / gamma) [s]
  double limit_dt = 0.0;        ///< 0.5 / rate [s]: larger steps are refused
  std::string stiffest;         ///< which contact, in words
};

/// Advice for one contact of stiffness k [N/m], effective mass [kg] and
/// damping rate gamma [1/s].
StepAdvice advise_step(double k, double m_eff, double gamma, const std::string& what);

}  // namespace polydem
