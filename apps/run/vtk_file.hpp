// The particles as a legacy-format VTK polygon file for ParaView: one cell
// per particle (discs as 32-gons), with cell data id, shape, speed [m/s],
// velocity [m/s], angular velocity [rad/s] and cluster label.
#pragma once

#include "polydem/observe/clusters.hpp"

#include <filesystem>

namespace polydem::run {

/// clusters may be null (the field is then left out). Written atomically.
void write_vtk(const System& system, const Clusters* clusters, double time, const std::filesystem::path& path);

}  // namespace polydem::run
