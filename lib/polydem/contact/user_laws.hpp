// Contact laws defined in a program, outside the library: derive from
// NormalLaw or TangentialLaw, put a shared pointer to the law into
// ContactModel (UserNormalLaw::Params, UserTangentialLaw::Params), and a
// System runs with it like with a built-in law. The force pass calls it
// through one virtual call per contact (the built-in laws are inlined); the
// narrow phase gives it both the overlap area and the depth. A user law has
// no stored-energy report (ContactStats::elastic_energy is NaN) and is held
// to the energy guard's looser tolerance, as the area law is.
// docs/EXTENDING.md walks through an example; tests/contact/test_user_law.cpp
// runs one.
#pragma once

#include "polydem/contact/law_parameter.hpp"
#include "polydem/geometry/contact_geometry.hpp"

#include <memory>
#include <string>
#include <vector>

namespace polydem {

/// A normal force law. Sign convention of normal_laws.hpp: v_n < 0 while
/// the bodies approach, and the returned F_N [N] is positive when repulsive.
class NormalLaw {
 public:
  virtual ~NormalLaw() = default;
  /// Its name in messages.
  virtual std::string name() const = 0;
  /// F_N [N] from the overlap (area [m^2] and depth [m] both filled in),
  /// the reduced mass [kg] and the normal relative velocity [m/s].
  virtual double force(const ContactGeometry& g, double m_eff, double v_n) const = 0;
  /// The elastic part of F_N alone [N]: |elastic| x depth bounds the stored
  /// energy in the energy guard.
  virtual double elastic(const ContactGeometry& g) const = 0;
  /// Its parameters with units and ranges, checked when a System is built.
  virtual std::vector<LawParameter> parameters() const { return {}; }
  /// The stiffest contact it can form between these bodies (advise_step()).
  virtual StepAdvice advice(const LawContext& context) const = 0;
  /// A damping rate [1/s] for the guards' hints (0: none to speak of).
  virtual double damping_rate() const { return 0.0; }
};

/// A tangential force law with one double of history per contact (a
/// spring length, say), which lives while the contact does and is reset to
/// 0 when it ends. Sign convention of tangential_laws.hpp.
class TangentialLaw {
 public:
  virtual ~TangentialLaw() = default;
  /// Its name in messages.
  virtual std::string name() const = 0;
  /// F_T [N] along the tangent from the history (advanced here), the
  /// tangential relative velocity [m/s], the step [s], the reduced mass
  /// [kg] and the normal force [N]; `sliding` reports a Coulomb cap.
  virtual double force(double& history, double v_t, double dt, double m_eff, double f_n, bool& sliding) const = 0;
  /// Its parameters with units and ranges, checked when a System is built.
  virtual std::vector<LawParameter> parameters() const { return {}; }
  /// The stiffest contact it can form between these bodies (advise_step()).
  virtual StepAdvice advice(const LawContext& context) const = 0;
};

/// The force pass's view of a NormalLaw.
struct UserNormalLaw {
  /// The law, shared (a ContactModel may be copied).
  struct Params {
    using Law = UserNormalLaw;              ///< the law these parameters are for
    std::shared_ptr<const NormalLaw> law;  ///< the user's law (must not be null in a System)
    /// The name in messages.
    const char* law_name() const { return "user normal law"; }
    /// The user's law's parameters.
    std::vector<LawParameter> parameters() const { return law ? law->parameters() : std::vector<LawParameter>{}; }
  };
  static constexpr bool needs_area = true;      ///< the area is computed for a user's law
  static constexpr bool has_potential = false;  ///< no stored-energy report
  static constexpr const char* name = "user";   ///< the law's name
  /// NormalLaw::force.
  static double force(const Params& p, const ContactGeometry& g, double m_eff, double v_n) {
    return p.law->force(g, m_eff, v_n);
  }
  /// NormalLaw::elastic.
  static double elastic(const Params& p, const ContactGeometry& g) { return p.law->elastic(g); }
  /// None reported: 0.
  static double potential(const Params&, const ContactGeometry&) { return 0.0; }
  /// NormalLaw::damping_rate.
  static double damping_rate(const Params& p) { return p.law->damping_rate(); }
  /// NormalLaw::advice.
  static StepAdvice advice(const Params& p, const LawContext& c) { return p.law->advice(c); }
};

/// The force pass's view of a TangentialLaw.
struct UserTangentialLaw {
  static constexpr int history_doubles = 1;  ///< one double per contact
  /// The law, shared (a ContactModel may be copied).
  struct Params {
    using Law = UserTangentialLaw;              ///< the law these parameters are for
    std::shared_ptr<const TangentialLaw> law;  ///< the user's law (must not be null in a System)
    /// The name in messages.
    const char* law_name() const { return "user tangential law"; }
    /// The user's law's parameters.
    std::vector<LawParameter> parameters() const { return law ? law->parameters() : std::vector<LawParameter>{}; }
  };
  static constexpr const char* name = "user";  ///< the law's name
  /// TangentialLaw::force.
  static double force(const Params& p, double& history, double v_t, double dt, double m_eff, double f_n,
                      bool& sliding) {
    return p.law->force(history, v_t, dt, m_eff, f_n, sliding);
  }
  /// TangentialLaw::advice.
  static StepAdvice advice(const Params& p, const LawContext& c) { return p.law->advice(c); }
};

}  // namespace polydem
