// ContactModel: which normal and tangential laws a scene uses, with their
// parameters. The choice is made once per scene; the force pass is then a
// template instantiated for that pair of laws (visit_laws()), so nothing a
// scene does not use (areas for depth laws, springs for frictionless scenes)
// is computed.
#pragma once

#include "polydem/contact/law_parameter.hpp"
#include "polydem/contact/normal_laws.hpp"
#include "polydem/contact/tangential_laws.hpp"
#include "polydem/contact/user_laws.hpp"

#include <string>
#include <utility>
#include <variant>

namespace polydem {

/// The normal laws a System can run: the built-in ones and a user's.
using NormalModel = std::variant<AreaLaw::Params, LinearDepthLaw::Params, HertzLaw::Params, UserNormalLaw::Params>;
/// The tangential laws: none, the Cundall-Strack spring, a user's.
using TangentialModel = std::variant<Frictionless::Params, CundallStrack::Params, UserTangentialLaw::Params>;

/// The contact laws of a System: a normal law and a tangential law, each
/// with its parameters (see MODEL.md; the paper preset is
/// paper::contact_model()).
struct ContactModel {
  /// Normal law and its parameters (default: the paper's area law).
  NormalModel normal = AreaLaw::Params{};
  /// Tangential law and its parameters (default: none, frictionless).
  TangentialModel tangential = Frictionless::Params{};

  /// Whether there is a tangential law.
  bool frictional() const { return !std::holds_alternative<Frictionless::Params>(tangential); }
  /// The Cundall-Strack parameters, or nullptr for another tangential law.
  CundallStrack::Params* cundall_strack() { return std::get_if<CundallStrack::Params>(&tangential); }
  /// The Cundall-Strack parameters, or nullptr for another tangential law.
  const CundallStrack::Params* cundall_strack() const { return std::get_if<CundallStrack::Params>(&tangential); }

  /// Checks every parameter of both laws; throws InvalidArgument naming
  /// the parameter as `where` + its name ("contact.k_n", or
  /// "AreaLaw: k_n" when `where` is empty) with its allowed range.
  void validate(const std::string& where = "") const;
  /// The stiffer of the two laws' time-step advice.
  StepAdvice advice(const LawContext& context) const;
  /// The normal law's damping rate [1/s] (0 for Hertz).
  double damping_rate() const;
  /// Whether the normal law has a potential (a stored elastic energy).
  bool has_potential() const;
};

/// Calls f(Normal{}, normal params, Tangential{}, tangential params) with
/// the model's two laws as types: the one dispatch on the laws, made once
/// per force pass.
template <class F>
decltype(auto) visit_laws(const ContactModel& m, F&& f) {
  return std::visit(
      [&](const auto& np, const auto& tp) -> decltype(auto) {
        using N = typename std::decay_t<decltype(np)>::Law;
        using T = typename std::decay_t<decltype(tp)>::Law;
        return f(N{}, np, T{}, tp);
      },
      m.normal, m.tangential);
}

}  // namespace polydem
