// Named parameter sets. `paper` is the model of Kanzaki et al. (2010),
// section 2, with the areal density the paper does not give calibrated here.
//
// Calibration (issue 4): two 1 x d rectangles meeting face-on on their long
// sides at 1 m/s relative speed with gamma_N = 1e3 1/s lose 70% of their
// kinetic energy (fig. 1b: "around 70% of the pair's incoming relative kinetic
// energy is lost"). Face-on, the overlap area is d x depth, so the contact is
// a linear damped oscillator, m_eff x'' = -k_n d x - m_eff gamma x', with
// m_eff = rho d / 2: omega0^2 = 2 k_n / rho, independent of d. Energy ratio
// e^2 = 0.3 with e = exp(-gamma t_c / 2) gives t_c = -ln(0.3) / gamma
// = 1.204 ms, then omega0^2 = (pi / t_c)^2 + gamma^2 / 4 and
// rho = 2 k_n / omega0^2 = 1.1335e-4 kg/m^2 (k_n = 400 N/m^2).
// At the paper's dt = 1e-6 s that is about 1200 steps per collision.
//
// Units: k_n is read as N/m^2 (force per overlap area; the paper's "N m" is
// garbled), so k_t = 0.1 k_n needs a length: the short side S1 = 1 m, giving
// k_t = 40 N/m. gamma_T = gamma_N / 3, mu = 0.25.
#pragma once

#include "polydem/contact/contact_model.hpp"

namespace polydem::paper {

inline constexpr double k_n = 4e2;             ///< [N/m^2]
inline constexpr double kt_over_kn = 0.1;      ///< times S1 = 1 m: k_t [N/m]
inline constexpr double gamma_ratio = 3.0;     ///< gamma_N / gamma_T
inline constexpr double mu = 0.25;
inline constexpr double dt = 1e-6;             ///< [s]
inline constexpr double calibration_gamma = 1e3;           ///< [1/s]
inline constexpr double calibration_energy_ratio = 0.3;    ///< after/before at 1 m/s face-on
inline constexpr double weak_gamma = 1.0;      ///< the paper's weak damping [1/s]
inline constexpr double strong_gamma = 1e3;    ///< the paper's strong damping [1/s]

/// The calibrated areal density [kg/m^2] (see the header comment).
double areal_density();
/// Collision time of an undamped face-on collision with the preset [s].
double undamped_collision_time();

/// The paper's contact model for a normal damping rate gamma_n [1/s]:
/// area law, Cundall-Strack friction, no clamp (as the paper). Not checked
/// here: ContactModel::validate() says what is wrong with a gamma_n out of
/// range, and a System checks its model when it is built.
ContactModel contact_model(double gamma_n);

}  // namespace polydem::paper
