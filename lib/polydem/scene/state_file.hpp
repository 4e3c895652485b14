// State files: a gas's particles as text (CSV), to start a run from.
//
// A state file holds, for every particle, its species (an index into the
// scene's particle species, and which of a Voronoi species' cells), its
// position, angle, velocity and spin, written with 17 significant digits so
// that reading it back gives every value to the last bit; and, in its
// header, the box and the time of the run that wrote it. polydem-run writes
// one at every snapshot time (state_tTTTT.TTT.csv); a scene starts from one
// with `[gas] start = "FILE"` (Scene::start), so a run can continue from any
// snapshot with other parameters. The format is documented in
// data/scenes/README.md ("State files").
//
// A state file is not a checkpoint: it has no integrator history, no
// tangential springs and no pair list, so a run started from it is a new run
// (its clock starts at 0) from that state, not the old run continued. To
// continue a run bit for bit, resume its checkpoint (polydem-run --resume).
#pragma once

#include "polydem/state/box.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace polydem {

class System;
struct Scene;

/// One particle of a state file; SI units.
struct ParticleState {
  std::uint32_t species = 0;  ///< index into Scene::species
  std::uint32_t variant = 0;  ///< which of the species' shapes (Voronoi cells; 0 otherwise)
  double x = 0.0;             ///< centroid x [m]
  double y = 0.0;             ///< centroid y [m]
  double angle = 0.0;         ///< [rad]
  double vx = 0.0;            ///< velocity x [m/s]
  double vy = 0.0;            ///< velocity y [m/s]
  double spin = 0.0;          ///< angular velocity [rad/s]
};

/// A gas's state: the particles in the order of their ids (particle k of
/// the list becomes particle id k of a System built from it).
struct GasState {
  double time = 0.0;  ///< the time of the run that wrote it [s] (a record; a run started from it starts at 0)
  Box box;            ///< periodic or walls
  std::vector<ParticleState> particles;  ///< in id order
  /// Each particle's line in the text it was parsed from (1-based; empty
  /// for a state made in memory), for messages.
  std::vector<std::size_t> lines;
};

/// The state file's text: a commented header and one CSV row per particle.
std::string state_csv(const GasState& state);

/// Parses a state file's text strictly; `origin` names it in messages
/// ("ORIGIN:LINE: what is wrong"). Throws InvalidArgument.
GasState parse_state_csv(const std::string& text, const std::string& origin);

/// A state file's text, unparsed: a regular file of at most a quarter of
/// the machine's memory (and 20 GB). Throws InvalidArgument.
std::string read_state_text(const std::string& path);

/// Reads and parses a state file (read_state_text, parse_state_csv).
/// Throws InvalidArgument.
GasState read_state_file(const std::string& path);

/// The state of `system`, a System built from `scene` by build_system():
/// the species and variant of each particle come from the scene's order of
/// shapes. Particles are listed in id order.
GasState gas_state(const System& system, const Scene& scene);

}  // namespace polydem
