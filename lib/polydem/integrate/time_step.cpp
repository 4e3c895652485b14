#include "polydem/integrate/time_step.hpp"

#include <algorithm>
#include <cmath>

namespace polydem {

StepRule step_rule(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::gear_pc5: return {50.0, kDampedStep, 0.16, 0.018};
    case IntegratorKind::velocity_verlet: return {20.0, 0.15, 1.0, 0.11};
    case IntegratorKind::semi_implicit_euler: return {100.0, 0.3, 2.0, 0.22};
  }
  return {};
}

StepAdvice for_scheme(StepAdvice a, IntegratorKind scheme) {
  const StepRule r = step_rule(scheme);
  a.recommended_dt = a.collision_time / r.steps_per_collision;
  if (a.damping > 0.0) a.recommended_dt = std::min(a.recommended_dt, r.damped_step / a.damping);
  return a;
}

StepAdvice advise_step(double k, double m_eff, double gamma, const std::string& what, IntegratorKind scheme) {
  StepAdvice a;
  a.stiffness = k;
  a.effective_mass = m_eff;
  a.damping = gamma;
  a.stiffest = what;
  const double w0 = std::sqrt(k / m_eff);
  const double half = 0.5 * gamma;
  const double overdamped = half > w0 ? half + std::sqrt(half * half - w0 * w0) : 0.0;
  a.rate = std::max(w0, overdamped);
  a.collision_time = M_PI / a.rate;
  a.limit_dt = 0.5 / a.rate;
  return for_scheme(a, scheme);
}

}  // namespace polydem
