#include "polydem/observe/speeds.hpp"

#include "polydem/core/error.hpp"

#include <cmath>

namespace polydem {

SpeedDistribution speed_distribution(const Particles& p, int bins, double c_max) {
  require(bins >= 1 && bins <= 1000000, "speed_distribution", "bins = " + std::to_string(bins) + " must be 1 to 1e6");
  require(std::isfinite(c_max) && c_max > 0.0, "speed_distribution", "c_max must be finite and > 0");
  require(p.size() > 0, "speed_distribution", "no particles");
  SpeedDistribution out;
  out.c_max = c_max;
  out.density.assign(static_cast<std::size_t>(bins), 0.0);
  std::vector<double> v(p.size());
  double sum = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    v[k] = std::hypot(p.vx[k], p.vy[k]);
    sum += v[k];
  }
  out.mean_speed = sum / static_cast<double>(p.size());
  if (out.mean_speed <= 0.0) return out;  // all at rest: no distribution to show
  const double w = out.width();
  for (double s : v) {
    const double c = s / out.mean_speed;
    if (c >= c_max) {
      ++out.beyond;
      continue;
    }
    out.density[std::min(out.density.size() - 1, static_cast<std::size_t>(c / w))] += 1.0;
  }
  for (double& d : out.density) d /= static_cast<double>(p.size()) * w;
  return out;
}

double maxwell_2d(double c) { return 0.5 * M_PI * c * std::exp(-0.25 * M_PI * c * c); }

}  // namespace polydem
