// Initial states of a gas: random non-overlapping placement, random
// orientations, Gaussian velocities with zero total momentum (paper
// section 3: "initially the particles are homogeneously distributed and
// their translational and rotational velocities follow Gaussian
// distributions"). Reproducible from the seed: the random numbers come from
// the standard-defined mt19937_64 stream with polydem's own mapping to
// uniform and Gaussian deviates, not from the library's distributions.
#pragma once

#include "polydem/simulation/system.hpp"

#include <cstdint>
#include <vector>

namespace polydem {

/// How add_random_gas draws a gas.
struct GasParams {
  std::uint64_t seed = 1;                 ///< random seed
  double velocity_sigma = 1.0;            ///< std. deviation of each velocity component [m/s]
  double angular_velocity_sigma = 0.0;    ///< std. deviation of the angular velocity [rad/s]
  int attempts_per_particle = 2000;       ///< random tries before placement gives up
};

/// Adds one particle per entry of `shapes` (indices of registered shapes) at
/// random non-overlapping poses inside the system's box (periodic or walled;
/// an open box is refused). Throws InvalidArgument naming the particle and the
/// area fraction reached when no free spot is found in attempts_per_particle
/// tries (random sequential addition jams near an area fraction of 0.5 for
/// discs and earlier for long rectangles).
void add_random_gas(System& system, const std::vector<std::uint32_t>& shapes, const GasParams& params);

/// Side of the square periodic box that holds the given shapes at area
/// fraction phi [m].
double box_side_for(const System& system, const std::vector<std::uint32_t>& shapes, double phi);

}  // namespace polydem
