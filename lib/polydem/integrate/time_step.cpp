#include "polydem/integrate/time_step.hpp"

#include <algorithm>
#include <cmath>

namespace polydem {

StepAdvice advise_step(double k, double m_eff, double gamma, const std::string& what) {
  StepAdvice a;
  a.stiffness = k;
  a.effective_mass = m_eff;
  a.stiffest = what;
  const double w0 = std::sqrt(k / m_eff);
  const double half = 0.5 * gamma;
  const double overdamped = half > w0 ? half + std::sqrt(half * half - w0 * w0) : 0.0;
  a.rate = std::max(w0, overdamped);
  a.collision_time = M_PI / a.rate;
  // Strong damping: Gear PC5 is stable for a damped mode only while its rate
  // x dt stays below about 0.16, and a particle pressed by several
  // neighbours has modes a few times gamma; gamma dt <= 0.025 keeps a margin
  // (it binds above gamma ~ 1e3 1/s for the paper's particles, whose t_c / 50
  // gives gamma dt = 0.024 at the paper's gamma_N = 1e3 1/s).
  a.recommended_dt = a.collision_time / 50.0;
  if (gamma > 0.0) a.recommended_dt = std::min(a.recommended_dt, kDampedStep / gamma);
  a.limit_dt = 0.5 / a.rate;
  return a;
}

}  // namespace polydem
