// Halo: what a System asks of the layer that spreads one system over
// several processes (lib/polydem/parallel, docs/PARALLEL.md). The System
// holds the particles its process owns and ghosts, copies of the particles
// other processes own near its own; it steps them all with the same stages
// as ever and calls the halo at four points only:
//   - stage 3, the neighbours: the largest move since the list was built,
//     combined over the processes (max()), so that all rebuild together;
//   - at a list build, before it: rebuild() hands particles that left this
//     process's region to their new owners and fetches the ghosts anew;
//   - after a step's correction (and after the first step's preparation):
//     refresh() overwrites every ghost with its owner's state;
//   - the guards and the conserved quantities: sum(), max() and agree().
// Every process calls these in the same order (they are collective). The
// interface knows no MPI; the System knows nothing of the processes beyond
// it.
#pragma once

#include "polydem/core/exact_sum.hpp"

#include <cstdint>
#include <string>

namespace polydem {

class System;

/// The processes a System is spread over, as the System sees them (above).
class Halo {
 public:
  virtual ~Halo() = default;
  /// The largest of every process's `mine`.
  virtual double max(double mine) = 0;
  /// The sum of every process's `mine`, added in process order.
  virtual double sum(double mine) = 0;
  /// The sum of every process's `mine` (exact).
  virtual std::uint64_t sum(std::uint64_t mine) = 0;
  /// The sum of every process's `mine` (exact: the same bits whatever the
  /// processes and their particles' order).
  virtual ExactSum sum(const ExactSum& mine) = 0;
  /// The first non-empty message in process order (empty if none): a guard
  /// that stops one process stops all with its message.
  virtual std::string agree(const std::string& mine) = 0;
  /// At a list build, before it (stage 3, mid-step): moves particles to
  /// their owners and the ghosts anew, through System::redistribute().
  virtual void rebuild(System& system) = 0;
  /// Overwrites every ghost with its owner's state (System::unpack_record()).
  virtual void refresh(System& system) = 0;
};

}  // namespace polydem
