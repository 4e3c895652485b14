// Output tables of a run, and the time tags of snapshot file names. Files are
// written through an OutputFolder (../common/output_folder.hpp): atomically,
// and named in the folder's manifest.
#pragma once

#include "../common/files.hpp"
#include "polydem/scene/scene.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace polydem::run {

namespace fs = std::filesystem;
using files::write_atomically;

/// A CSV table: a header and rows of numbers, written with full precision.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  std::string to_csv() const;
};

/// "t0045.000": the time tag of snapshot file names (polydem::snapshot_tag).
inline std::string time_tag(double t) { return snapshot_tag(t); }

}  // namespace polydem::run
