// Coarse-grained fields (paper figs. 3-4, right column): the box cut into
// nx x ny cells; per cell the area fraction (the areas of the particles whose
// centroid lies in it, over the cell's area) and the mean velocity of those
// particles weighted by mass (momentum over mass: the velocity of the
// cell's centre of mass).
#pragma once

#include "polydem/simulation/system.hpp"

#include <vector>

namespace polydem {

/// Area fraction, velocity and count coarse-grained on a grid of cells.
struct CoarseField {
  int nx = 0;                                      ///< cells along x
  int ny = 0;                                      ///< cells along y
  Vec2 lower = Vec2::Zero();                       ///< the grid's lower-left corner [m]
  Vec2 cell = Vec2::Zero();                        ///< a cell's sides [m]
  std::vector<double> area_fraction;               ///< per cell, row-major from the lower left
  std::vector<Vec2> velocity;                      ///< [m/s]; zero in empty cells
  std::vector<int> count;                          ///< particles per cell
  /// The index of cell (ix, iy) into the per-cell arrays.
  std::size_t index(int ix, int iy) const { return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix); }
  /// The centre of cell (ix, iy) [m].
  Vec2 centre(int ix, int iy) const { return lower + Vec2((ix + 0.5) * cell.x(), (iy + 0.5) * cell.y()); }
};

/// Needs a box (periodic or walls). 1 <= nx, ny <= 4096.
CoarseField coarse_grain(const System& system, int nx, int ny);

}  // namespace polydem
