#include "polydem/simulation/presets.hpp"

#include "polydem/core/error.hpp"

#include <cmath>

namespace polydem::paper {

double areal_density() {
  const double g = calibration_gamma;
  const double tc = -std::log(calibration_energy_ratio) / g;  // e^2 = exp(-g tc)
  const double w0sq = (M_PI / tc) * (M_PI / tc) + 0.25 * g * g;
  return 2.0 * k_n / w0sq;
}

double undamped_collision_time() { return M_PI / std::sqrt(2.0 * k_n / areal_density()); }

ContactModel contact_model(double gamma_n) {
  ContactModel m;
  AreaLaw::Params a;
  a.k_n = k_n;
  a.gamma_n = gamma_n;
  m.normal = a;
  m.tangential = CundallStrack::Params{kt_over_kn * k_n * 1.0, gamma_n / gamma_ratio, mu};
  return m;
}

}  // namespace polydem::paper
