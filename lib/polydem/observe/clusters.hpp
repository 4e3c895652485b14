// Clusters: connected components of the contact graph (paper section 3: two
// particles belong to one cluster when they overlap by more than 1e-6 m^2).
// Contacts through a periodic boundary connect like any other, so a cluster
// may wrap around the box.
#pragma once

#include "polydem/observe/contacts.hpp"

#include <cstdint>
#include <vector>

namespace polydem {

/// Clusters: the components of the contact graph (paper section 3).
struct Clusters {
  std::vector<std::uint32_t> label;  ///< per slot: its cluster, 0..count-1, numbered by lowest slot
  std::vector<std::uint32_t> size;   ///< per cluster: number of particles
  std::size_t largest = 0;           ///< size of the largest cluster (1 when nothing touches)
  /// The number of clusters (single particles included).
  std::size_t count() const { return size.size(); }
  /// Clusters of at least two particles.
  std::size_t multi() const;
  /// histogram[s] = number of clusters of size s (index 0 unused).
  std::vector<std::size_t> size_histogram() const;
};

/// Components of n particles joined by the contacts (union-find).
Clusters find_clusters(std::size_t n, const std::vector<Contact>& contacts);

}  // namespace polydem
