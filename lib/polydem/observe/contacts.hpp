// Contacts at the current positions, for the observables (paper section 3).
//
// The paper connects two particles when their overlap area exceeds 1e-6
// (read as m^2, with lengths in m; kPaperClusterAreaThreshold). These
// functions run a fresh neighbour search and the exact narrow phase, at
// sample times only: a scene that asks for no cluster observable never
// pays for them.
#pragma once

#include "polydem/core/tolerances.hpp"
#include "polydem/core/types.hpp"
#include "polydem/simulation/system.hpp"

#include <cstdint>
#include <vector>

namespace polydem {

/// Two particles in contact, as the observables count them.
struct Contact {
  std::uint32_t i = 0;           ///< the lower slot
  std::uint32_t j = 0;           ///< the higher slot (i < j)
  double area = 0.0;             ///< overlap area [m^2]
  Vec2 separation = Vec2::Zero();  ///< centroid of j's nearest image minus centroid of i [m]
};

/// Every pair whose overlap area exceeds min_area [m^2] (> 0), sorted by (i, j).
/// Each pair's geometry is computed from its lower id to its higher, so the
/// same pair gives the same bits in any slot order (and in any rank's part of
/// a system spread over MPI ranks, ghosts included).
std::vector<Contact> find_contacts(const System& system, double min_area = kPaperClusterAreaThreshold);

/// The orientation of a particle's long axis in the world [rad]: its angle
/// plus its shape's principal-axis angle (0 for discs).
double long_axis_angle(const System& system, std::size_t slot);

}  // namespace polydem
