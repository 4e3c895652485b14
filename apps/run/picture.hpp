// Snapshots like the paper's figs. 3-4: the particles as their polygons,
// shaded by speed (lighter is faster), and the coarse-grained velocity field
// as arrows, drawn with cairo into PNG and SVG files (atomically).
#pragma once

#include "polydem/observe/fields.hpp"

#include <filesystem>
#include <string>

namespace polydem::run {

struct PictureStyle {
  int width_px = 1000;    ///< image width; the height follows the box
  bool arrows = true;     ///< velocity field
  std::string title;
};

/// Writes stem.png and stem.svg. Needs a box (periodic or walls).
void draw_snapshot(const System& system, const CoarseField& field, const std::filesystem::path& stem,
                   const PictureStyle& style);

}  // namespace polydem::run
