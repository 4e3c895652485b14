// Homogeneity of a gas in a square periodic box: the variance of the
// particle counts in cells x cells boxes over the Poisson value (their
// mean). About 1 for a homogeneous gas; clusters raise it.
#pragma once

#include "polydem/simulation/system.hpp"

#include <algorithm>
#include <vector>

namespace polydem::validation {

/// Cells of about `cell_size` [m] along each side of the box.
inline double count_variance_ratio(const System& s, double cell_size) {
  const Box& box = s.params().box;
  const double side = box.size.x();
  const int cells = std::max(2, static_cast<int>(side / cell_size));
  std::vector<int> count(static_cast<std::size_t>(cells * cells), 0);
  const Particles& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int cx = std::clamp(static_cast<int>((p.x[i] - box.lower.x()) / side * cells), 0, cells - 1);
    const int cy = std::clamp(static_cast<int>((p.y[i] - box.lower.y()) / side * cells), 0, cells - 1);
    ++count[static_cast<std::size_t>(cy * cells + cx)];
  }
  const double mean = static_cast<double>(p.size()) / static_cast<double>(count.size());
  double var = 0.0;
  for (int c : count) var += (c - mean) * (c - mean);
  return var / static_cast<double>(count.size()) / mean;
}

}  // namespace polydem::validation
