// Normal force laws: small evaluators with a named Params struct and
// compile-time traits, so that the force pass asks the narrow phase only for
// what a law needs (an area costs a clipping for polygons and an edge sum for
// discs; a depth is free). Each law describes itself: its parameters with
// units and ranges (Params::parameters(), checked by check_parameters() for
// scene files and programs alike), its time-step advice (advice()) and its
// damping rate (damping_rate(), for the guards' hints). docs/EXTENDING.md
// shows how to add one, in the library or in a program of one's own
// (user_laws.hpp).
//
// Sign convention (all laws): n points from body i to body j; v_n is the
// normal component of v_rel = (velocity of j's contact point) - (velocity of
// i's), negative while the bodies approach. Each law returns the scalar F_N,
// positive when repulsive; j receives +F_N n and i receives -F_N n.
//
// Paper eq. (4) reads F_N = -k_n A - m_eff gamma_N v_rel,N with
// v_rel,N = (v_j - v_i) . n. As printed it cannot hold with one n for both
// terms: if the elastic term pushes i away from j, the damping term with that
// sign accelerates an approaching pair. polydem implements the physically
// consistent form, F_N = k_n A - m_eff gamma_N v_n, whose damping opposes the
// normal relative velocity.
#pragma once

#include "polydem/contact/law_parameter.hpp"
#include "polydem/core/error.hpp"
#include "polydem/geometry/contact_geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace polydem {

/// A spring-dashpot on an overlap measure X: F = k_n X - m_eff gamma_n v_n.
/// Measure supplies X, whether it needs the area, the default stiffness and
/// (for a potential) the stored energy; the two instances are below.
template <class Measure>
struct SpringDashpotLaw {
  /// The law's parameters (a ContactModel holds one).
  struct Params {
    using Law = SpringDashpotLaw;  ///< the law these parameters are for
    /// The law's name in messages ("AreaLaw", "LinearDepthLaw").
    static const char* law_name() { return Measure::law_name; }
    double k_n = Measure::default_k_n;  ///< stiffness [N/m^2 per area, N/m per depth]
    double gamma_n = 0.0;               ///< normal damping rate [1/s]
    bool clamp_repulsive = false;       ///< clip F_N at 0 (the paper's law has no clamp)
    /// k_n and gamma_n with their units and ranges.
    std::array<LawParameter, 2> parameters() const {
      return {{{"k_n", Measure::k_unit, k_n, 0.0, INFINITY, true}, {"gamma_n", "1/s", gamma_n, 0.0, 1e9, false}}};
    }
  };
  static constexpr bool needs_area = Measure::needs_area;        ///< the narrow phase must compute the overlap area
  static constexpr bool has_potential = Measure::has_potential;  ///< the elastic force derives from a stored energy
  static constexpr const char* name = Measure::name;             ///< the scene files' name ("area", "linear")

  /// Elastic part alone [N] (for the energy guard).
  static double elastic(const Params& p, const ContactGeometry& g) { return p.k_n * Measure::of(g); }
  /// Stored elastic energy [J] where a potential exists (else 0).
  static double potential(const Params& p, const ContactGeometry& g) {
    return has_potential ? 0.5 * p.k_n * Measure::of(g) * Measure::of(g) : 0.0;
  }
  /// F_N [N] (positive: repulsive) from the geometry, the reduced mass
  /// m_eff [kg] and the normal relative velocity v_n [m/s].
  static double force(const Params& p, const ContactGeometry& g, double m_eff, double v_n) {
    const double f = p.k_n * Measure::of(g) - m_eff * p.gamma_n * v_n;
    return p.clamp_repulsive ? std::max(0.0, f) : f;
  }
  /// The normal damping rate gamma_n [1/s].
  static double damping_rate(const Params& p) { return p.gamma_n; }
  /// The stiffest contact these bodies can form, for the time-step advice.
  static StepAdvice advice(const Params& p, const LawContext& c) { return Measure::advice(p.k_n, p.gamma_n, c); }
};

/// The overlap area: paper eq. (4), k_n in N/m^2 (paper: 4e2).
///
/// The area law has no potential: F = k_n A along the area gradient at the
/// chord's middle is not the gradient of any function of the poses, so an
/// elastic (gamma_n = 0) oblique collision of polygons changes the kinetic
/// energy by a dt-independent amount (about +-1% per collision measured for
/// 1 x 3 rectangles).
struct OverlapArea {
  static constexpr bool needs_area = true;             ///< yes: the measure is the area
  static constexpr bool has_potential = false;         ///< no potential (above)
  static constexpr double default_k_n = 4e2;           ///< the paper's k_n [N/m^2]
  static constexpr const char* name = "area";          ///< the scene files' name
  static constexpr const char* law_name = "AreaLaw";   ///< the name in messages
  static constexpr const char* k_unit = "N/m^2";       ///< k_n's unit
  /// The overlap area [m^2].
  static double of(const ContactGeometry& g) { return g.area; }
  /// Two faces pressed together, F = k_n L depth: the stiffest contact.
  static StepAdvice advice(double k_n, double gamma_n, const LawContext& c) {
    return advise_step(k_n * c.longest_edge, c.lightest_pair_mass(), gamma_n,
                       "face-to-face contact of length " + format_number(c.longest_edge) + " m (area law)");
  }
};

/// The overlap depth: a linear spring-dashpot, k_n in N/m, whose restitution
/// is the constant exp(-gamma t_c / 2) (the Haff's-law validation). Between
/// discs it has the potential k_n delta^2 / 2 (a polygon's depth has none).
struct OverlapDepth {
  static constexpr bool needs_area = false;                 ///< no: the depth is free
  static constexpr bool has_potential = true;               ///< k_n delta^2 / 2 between discs
  static constexpr double default_k_n = 1e3;                ///< [N/m]
  static constexpr const char* name = "linear";             ///< the scene files' name
  static constexpr const char* law_name = "LinearDepthLaw"; ///< the name in messages
  static constexpr const char* k_unit = "N/m";              ///< k_n's unit
  /// The overlap depth [m].
  static double of(const ContactGeometry& g) { return g.depth; }
  /// A linear spring-dashpot of stiffness k_n on the lightest pair.
  static StepAdvice advice(double k_n, double gamma_n, const LawContext& c) {
    return advise_step(k_n, c.lightest_pair_mass(), gamma_n, "linear spring-dashpot");
  }
};

/// The paper's law: F_N = k_n A - m_eff gamma_N v_n (eq. 4, signs consistent).
using AreaLaw = SpringDashpotLaw<OverlapArea>;
/// A linear spring-dashpot on the depth (discs): F_N = k_n delta - m_eff gamma_n v_n.
using LinearDepthLaw = SpringDashpotLaw<OverlapDepth>;

/// Viscoelastic Hertz law (Brilliantov, Spahn, Hertzsch & Poschel 1996):
/// F = rho delta^(3/2) + (3/2) A rho delta^(1/2) d(delta)/dt, with
/// d(delta)/dt = -v_n. Its restitution falls with impact speed, which gives
/// the t^(-5/3) cooling (Brilliantov & Poschel 2000).
struct HertzLaw {
  /// The law's parameters.
  struct Params {
    using Law = HertzLaw;  ///< the law these parameters are for
    /// The law's name in messages.
    static const char* law_name() { return "HertzLaw"; }
    double rho = 1e4;          ///< elastic constant [N/m^(3/2)]
    double dissipation = 0.0;  ///< A, the dissipative time scale [s]
    bool clamp_repulsive = true;  ///< Brilliantov's force turns attractive at the end; clip by default
    /// rho and dissipation with their units and ranges.
    std::array<LawParameter, 2> parameters() const {
      return {{{"rho", "N/m^1.5", rho, 0.0, INFINITY, true}, {"dissipation", "s", dissipation, 0.0, INFINITY, false}}};
    }
  };
  static constexpr bool needs_area = false;     ///< no: the law uses the depth
  static constexpr bool has_potential = true;   ///< (2/5) rho delta^(5/2)
  /// Stored elastic energy (2/5) rho delta^(5/2) [J].
  static double potential(const Params& p, const ContactGeometry& g) {
    return 0.4 * p.rho * g.depth * g.depth * std::sqrt(g.depth);
  }
  static constexpr const char* name = "hertz";  ///< the scene files' name

  /// Elastic part alone, rho delta^(3/2) [N].
  static double elastic(const Params& p, const ContactGeometry& g) {
    return p.rho * g.depth * std::sqrt(g.depth);
  }
  /// F_N [N] (positive: repulsive) from the depth and the normal relative
  /// velocity v_n [m/s] (the reduced mass is not used).
  static double force(const Params& p, const ContactGeometry& g, double, double v_n) {
    const double s = std::sqrt(g.depth);
    const double f = p.rho * s * (g.depth - 1.5 * p.dissipation * v_n);
    return p.clamp_repulsive ? std::max(0.0, f) : f;
  }
  /// No rate of its own: the damping scales with the elastic force.
  static double damping_rate(const Params&) { return 0.0; }
  /// The stiffness d F / d delta at the deepest overlap of the heaviest
  /// pair meeting at the peak speed.
  static StepAdvice advice(const Params& p, const LawContext& c) {
    const double mh = 0.5 * c.heaviest_mass, v = c.peak_speed;
    const double depth = std::pow(1.25 * mh * v * v / p.rho, 0.4);
    return advise_step(1.5 * p.rho * std::sqrt(depth), c.lightest_pair_mass(), 0.0,
                       "Hertz contact at " + format_number(v) + " m/s (depth " + format_number(depth) + " m)");
  }
};

}  // namespace polydem
