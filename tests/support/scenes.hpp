// Hand-built configurations whose observables are known in closed form.
#pragma once

#include "polydem/core/error.hpp"
#include "polydem/geometry/shapes.hpp"
#include "polydem/simulation/system.hpp"

#include <cmath>

namespace polydem::testing {

// Periodic 40 x 40 m box, rectangles 5 x 1 m (long side along x at angle 0):
//  ids 0-2  a stack at x = 10: y = 10, 10.95, 11.9 (overlaps 0.05 x 5 m)
//  ids 3-4  end to end through the boundary: x = 39 and 3.9, y = 20 (0.1 x 1)
//  ids 5-6  a T: (30, 10) at 0 and (30, 12.95) at pi/2 (0.05 x 1)
//  id 7     alone at (20, 5)
//  ids 8-9  (20, 30) and (20, 30.9999999): overlap 5e-7 m^2
inline System known_clusters_scene() {
  SystemParams sp;
  sp.box = Box::periodic(40.0, 40.0);
  System s(sp);
  const auto r = s.add_shape(paper_rectangle(5.0), 1.0);
  s.add_particle(r, Pose(10.0, 10.0, 0.0));
  s.add_particle(r, Pose(10.0, 10.95, 0.0));
  s.add_particle(r, Pose(10.0, 11.9, 0.0));
  s.add_particle(r, Pose(39.0, 20.0, 0.0));
  s.add_particle(r, Pose(3.9, 20.0, 0.0));
  s.add_particle(r, Pose(30.0, 10.0, 0.0));
  s.add_particle(r, Pose(30.0, 12.95, 0.5 * M_PI));
  s.add_particle(r, Pose(20.0, 5.0, 0.0));
  s.add_particle(r, Pose(20.0, 30.0, 0.0));
  s.add_particle(r, Pose(20.0, 30.9999999, 0.0));
  return s;
}

}  // namespace polydem::testing
