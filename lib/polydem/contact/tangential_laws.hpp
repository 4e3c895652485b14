// Tangential force laws, with the history they keep per contact
// (history_doubles: 0, or 1 for a spring length; the pair list and the walls
// keep one double per contact). Same convention as normal_laws.hpp: t = n turned +90 degrees,
// v_t = v_rel . t; the returned F_T acts on j along +t (and on i along -t).
#pragma once

#include "polydem/contact/law_parameter.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>

namespace polydem {

/// No tangential force: no history is kept and no tangential work is done.
struct Frictionless {
  static constexpr int history_doubles = 0;  ///< history kept per contact
  /// No parameters.
  struct Params {
    using Law = Frictionless;  ///< the law these parameters are for
    /// The law's name in messages.
    static const char* law_name() { return "Frictionless"; }
    /// None.
    std::span<const LawParameter> parameters() const { return {}; }
  };
  static constexpr const char* name = "none";  ///< the scene files' name
  /// No contribution to the time-step advice.
  static StepAdvice advice(const Params&, const LawContext&) { return {}; }
  /// F_T = 0, never sliding.
  static double force(const Params&, double&, double, double, double, double, bool& sliding) {
    sliding = false;
    return 0.0;
  }
};

/// Cundall-Strack spring with damping and a Coulomb cap (paper eqs. 5-6).
///
/// The spring xi [m] lives while the pair overlaps and grows as
/// d xi / dt = v_t, advanced by explicit Euler (paper section 2). The trial
/// force is F = -k_t xi - m_eff gamma_T v_t. Paper eq. (5), as printed,
/// F_T = -min(-k_t xi - m gamma_T |v_t|, mu |F_N|), mixes signs (|v_t| makes
/// the damping independent of the direction of sliding); polydem uses the
/// consistent form F_T = clamp(F, -mu |F_N|, +mu |F_N|).
///
/// Slip rule: when |F| exceeds the cap the contact slides, F_T = +-mu |F_N|,
/// and the spring is reset so that its elastic part alone equals the cap,
/// k_t |xi| = mu |F_N|, pointing as before. A contact that stops sliding
/// therefore resumes sticking from the cap, without a jump.
struct CundallStrack {
  /// The law's parameters (paper preset: k_t 40 N/m, gamma_T = gamma_N / 3, mu 0.25).
  struct Params {
    using Law = CundallStrack;  ///< the law these parameters are for
    /// The law's name in messages.
    static const char* law_name() { return "CundallStrack"; }
    double k_t = 40.0;       ///< spring stiffness [N/m]
    double gamma_t = 0.0;    ///< damping rate [1/s]
    double mu = 0.25;        ///< Coulomb friction coefficient (paper: 0.25)
    /// k_t, gamma_t and mu with their units and ranges.
    std::array<LawParameter, 3> parameters() const {
      return {{{"k_t", "N/m", k_t, 0.0, INFINITY, false},
               {"gamma_t", "1/s", gamma_t, 0.0, INFINITY, false},
               {"mu", "", mu, 0.0, 100.0, false}}};
    }
  };
  static constexpr int history_doubles = 1;  ///< the spring xi [m]
  static constexpr const char* name = "cundall_strack";  ///< the law's name (scene files: friction = true)

  /// Advances xi by v_t dt and returns F_T [N]; `sliding` reports the cap.
  static double force(const Params& p, double& xi, double v_t, double dt, double m_eff,
                      double f_n, bool& sliding) {
    xi += v_t * dt;
    const double trial = -p.k_t * xi - m_eff * p.gamma_t * v_t;
    const double cap = p.mu * std::abs(f_n);
    sliding = std::abs(trial) > cap;
    if (!sliding) return trial;
    const double f = std::copysign(cap, trial);
    xi = p.k_t > 0.0 ? -std::copysign(cap / p.k_t, trial) : 0.0;
    return f;
  }
  /// A tangential spring couples to rotation: for a disc the effective mass
  /// of tangential motion is m_eff / (1 + m_eff r^2 / I) >= m_eff / 3.5.
  static StepAdvice advice(const Params& p, const LawContext& c) {
    return advise_step(3.5 * p.k_t, c.lightest_pair_mass(), p.gamma_t, "tangential spring");
  }
};

}  // namespace polydem
