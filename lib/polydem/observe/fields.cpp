#include "polydem/observe/fields.hpp"

#include "polydem/core/error.hpp"

#include <algorithm>
#include <cmath>

namespace polydem {

CoarseField coarse_grain(const System& system, int nx, int ny) {
  require(nx >= 1 && nx <= 4096 && ny >= 1 && ny <= 4096, "coarse_grain",
          "cells " + std::to_string(nx) + " x " + std::to_string(ny) + " must be 1 to 4096 along each side");
  const Box& box = system.params().box;
  require(box.kind != BoundaryKind::open, "coarse_grain", "needs a box (periodic or walls)");
  const Particles& p = system.particles();
  CoarseField f;
  f.nx = nx;
  f.ny = ny;
  f.lower = box.lower;
  f.cell = Vec2(box.size.x() / nx, box.size.y() / ny);
  const auto cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  f.area_fraction.assign(cells, 0.0);
  f.velocity.assign(cells, Vec2::Zero());
  f.count.assign(cells, 0);
  std::vector<double> mass(cells, 0.0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const int ix = std::clamp(static_cast<int>(std::floor((p.x[k] - box.lower.x()) / f.cell.x())), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>(std::floor((p.y[k] - box.lower.y()) / f.cell.y())), 0, ny - 1);
    const std::size_t c = f.index(ix, iy);
    f.area_fraction[c] += system.shape(p.shape[k]).area();
    f.velocity[c] += p.mass[k] * Vec2(p.vx[k], p.vy[k]);
    mass[c] += p.mass[k];
    ++f.count[c];
  }
  const double cell_area = f.cell.x() * f.cell.y();
  for (std::size_t c = 0; c < cells; ++c) {
    f.area_fraction[c] /= cell_area;
    if (mass[c] > 0.0) f.velocity[c] /= mass[c];
  }
  return f;
}

}  // namespace polydem
