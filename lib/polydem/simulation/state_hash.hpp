// A fingerprint of a system's dynamic state, for determinism checks: two runs
// with the same scene, seed and build agree bit for bit exactly when their
// hashes agree (up to the odds of a 64-bit collision).
#pragma once

#include "polydem/simulation/system.hpp"

#include <cstdint>
#include <span>

namespace polydem {

/// FNV-1a over the bytes of every particle's position, angle, velocity and
/// angular velocity (in that order, each array in the order of the
/// particles' ids, so that reordering the slots changes nothing). Forces,
/// integrator history and springs are not included: they show up in the
/// positions one step later.
std::uint64_t state_hash(const System& system);

/// The same hash from the six arrays, each in the order of the ids (a
/// system gathered from the processes it was spread over).
std::uint64_t state_hash(std::span<const double> x, std::span<const double> y, std::span<const double> angle,
                         std::span<const double> vx, std::span<const double> vy, std::span<const double> omega);

}  // namespace polydem
