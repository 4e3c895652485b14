// Trajectory: a run's frames in trajectory.gsd, in HOOMD-blue's "hoomd"
// schema (1.4) over the GSD file layer (gsd_file.hpp), so that OVITO,
// HOOMD-blue, freud and gsd.hoomd read it as a particle trajectory with the
// polygons and discs drawn as themselves.
//
// Frame 0 holds what does not change: the box (configuration/box, Lz = 0,
// configuration/dimensions = 2), particles/N, the types (one per shape of
// the System, named by kind and index: "polygon0", "disc1", ...) with their
// shapes (particles/type_shapes: {"type": "Polygon", "rounding_radius": 0,
// "vertices": [...]} or {"type": "Sphere", "diameter": d}, in the body frame
// about the centroid, metres), particles/typeid, mass and moment_inertia.
// Every frame holds configuration/step (the steps taken so far, the warm-up's
// included) and, in particle
// id order:
//   particles/position     float32 N x 3: x, y relative to the box centre
//                          (the schema's box runs from -L/2 to L/2), 0
//   particles/orientation  float32 N x 4: (cos a/2, 0, 0, sin a/2), the
//                          rotation by the angle a about z
//   particles/velocity     float32 N x 3 [m/s]
//   log/time_s             float64: the run's time t [s] (after the warm-up)
//   log/particles/omega_rad_per_s  float64 N: angular velocities
//   log/particles/cluster  uint32 N: cluster label (the paper's contact
//                          rule; clusters numbered in the order of their
//                          lowest particle id, 0 upwards)
//   log/particles/contacts uint32 N: how many particles each one touches
// and with double precision asked for, the state files' values to the bit:
//   log/particles/position_m        float64 N x 2: x, y in polydem's own
//                                   coordinates (as in state_*.csv)
//   log/particles/angle_rad         float64 N
//   log/particles/velocity_m_per_s  float64 N x 2
#pragma once

#include "gsd_file.hpp"
#include "polydem/simulation/system.hpp"

#include <string>
#include <vector>

namespace polydem::run {

inline constexpr const char* kTrajectoryFile = "trajectory.gsd";

class Trajectory {
 public:
  /// The chunk names of a run's frames (the float64 state with `exact`).
  static std::vector<std::string> names(bool exact);
  /// About how many bytes a frame of n particles takes (frame 0 a little more).
  static double frame_bytes(std::size_t n, bool exact);
  /// Frames into `writer`, made for names(exact).
  Trajectory(GsdWriter writer, bool exact) : writer_(std::move(writer)), exact_(exact) {}
  /// One frame of `whole` (every particle) at run time t [s], after `step` steps.
  void write(const System& whole, double t, std::uint64_t step);
  /// The file's state after the last frame (kept in checkpoints).
  GsdMark mark() const { return writer_.mark(); }
  std::uint64_t frames() const { return writer_.frames(); }

 private:
  GsdWriter writer_;
  bool exact_;
};

}  // namespace polydem::run
