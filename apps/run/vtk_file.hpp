// The particles for ParaView and VTK: one XML PolyData file (.vtp) per
// snapshot time, binary (raw appended, little-endian, UInt64 headers), and a
// collection (.pvd) that lists them with their times, so that ParaView opens
// the run as one animated dataset.
//
// One polygon cell per particle, in id order (a disc as a 32-gon). Cell data: id, shape
// (the species' index), speed [m/s], velocity [m/s], angular_velocity
// [rad/s] and, when given, cluster (the label of the particle's cluster).
// Point data: velocity [m/s], the rigid-body velocity v + omega x r of each
// outline point (arrows on the corners show the spin).
#pragma once

#include "polydem/observe/clusters.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace polydem::run {

/// The .vtp file of the System's particles at `time` [s]; clusters may be
/// null (the cell array is then left out).
std::string vtp_text(const System& system, const Clusters* clusters, double time);

/// The .pvd collection of (time [s], file name relative to the .pvd) pairs.
std::string pvd_text(const std::vector<std::pair<double, std::string>>& datasets);

}  // namespace polydem::run
