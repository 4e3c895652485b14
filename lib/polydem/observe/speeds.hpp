// Speed distribution P(c), c = v / mean(v) (paper fig. 7), beside the 2D
// Maxwellian for the same scaled variable, P(c) = (pi c / 2) exp(-pi c^2 / 4)
// (a Gaussian velocity of either component variance sigma^2 has mean speed
// sigma sqrt(pi/2); its speed density, rescaled, is this).
#pragma once

#include "polydem/state/particles.hpp"

#include <vector>

namespace polydem {

/// P(c), the distribution of c = v / mean(v) (paper fig. 7), as a histogram.
struct SpeedDistribution {
  double c_max = 4.0;            ///< histogram range 0..c_max
  std::vector<double> density;   ///< P(c) per bin, normalised over all particles
  double mean_speed = 0.0;       ///< [m/s]
  std::size_t beyond = 0;        ///< particles with c >= c_max (counted in the normalisation)
  /// A bin's width in c.
  double width() const { return c_max / static_cast<double>(density.size()); }
  /// The centre of bin k in c.
  double centre(std::size_t k) const { return (static_cast<double>(k) + 0.5) * width(); }
};

/// Translational speeds of the centroids (momentum is zero in a free gas, so
/// no mean flow is subtracted). bins >= 1, c_max > 0.
SpeedDistribution speed_distribution(const Particles& p, int bins = 40, double c_max = 4.0);

/// The 2D Maxwellian of c = v / mean(v).
double maxwell_2d(double c);

}  // namespace polydem
