// Irregular convex polygons from a random Voronoi tessellation (paper section
// 2, after Tillemans & Herrmann 1995).
//
// Seeds sit on a rectangular lattice of spacing d (along x) by 1 (along y),
// each displaced at random, independently in x and y and uniformly, by up to
// a/2 of the lattice spacing in that direction: every seed stays inside its
// own lattice cell, which is why 0 <= a < 1. The lattice is periodic (a
// torus of columns x rows sites), so every cell is complete and all cells are
// statistically alike; each Voronoi cell is one particle. With a = 0 every
// cell is exactly the paper's d x 1 rectangle; the mean cell area is always d.
#pragma once

#include "polydem/geometry/polygon.hpp"

#include <cstdint>
#include <vector>

namespace polydem {

/// The tessellation voronoi_polygons() draws cells from (paper section 2).
struct VoronoiParams {
  double aspect_ratio = 1.0;   ///< d: lattice spacing along x [m] (spacing along y is 1 m); >= 1
  double irregularity = 0.25;  ///< a: seed displacement as a fraction of the spacing; 0 <= a < 1
  int columns = 8;             ///< lattice sites along x; >= 3
  int rows = 8;                ///< lattice sites along y; >= 3
  std::uint64_t seed = 1;      ///< random seed; same seed, same polygons
};

/// columns x rows polygons, each centred on its centroid (body frame).
/// Throws InvalidArgument for parameters outside the documented ranges.
std::vector<ConvexPolygon> voronoi_polygons(const VoronoiParams& params);

}  // namespace polydem
