#include "polydem/state/box.hpp"

#include "polydem/core/error.hpp"

#include <cmath>
#include <limits>

namespace polydem {

namespace {
Box make(BoundaryKind kind, double lx, double ly, const Vec2& lower, const char* where) {
  require(std::isfinite(lx) && std::isfinite(ly) && lx > 0.0 && ly > 0.0, where,
          "box sides " + format_number(lx) + " m x " + format_number(ly) +
              " m must be finite and > 0");
  require(lower.allFinite(), where, "the box's lower corner must be finite");
  Box b;
  b.kind = kind;
  b.lower = lower;
  b.size = Vec2(lx, ly);
  return b;
}
}  // namespace

Box Box::periodic(double lx, double ly, const Vec2& lower) {
  return make(BoundaryKind::periodic, lx, ly, lower, "Box::periodic");
}
Box Box::walls(double lx, double ly, const Vec2& lower) {
  return make(BoundaryKind::walls, lx, ly, lower, "Box::walls");
}

void Box::wrap_outside(double& x, double& y, std::int32_t& ix, std::int32_t& iy) const {
  const double fx = std::floor((x - lower.x()) / size.x());
  const double fy = std::floor((y - lower.y()) / size.y());
  if (!(std::abs(fx) <= 1e6 && std::abs(fy) <= 1e6)) {  // also NaN
    x = y = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  if (fx != 0.0) {
    x -= fx * size.x();
    ix += static_cast<std::int32_t>(fx);
  }
  if (fy != 0.0) {
    y -= fy * size.y();
    iy += static_cast<std::int32_t>(fy);
  }
  // Round-off can leave x == lower + size exactly; fold it back.
  if (x >= lower.x() + size.x()) { x -= size.x(); ++ix; }
  if (y >= lower.y() + size.y()) { y -= size.y(); ++iy; }
}

void Box::require_minimum_image(double range) const {
  if (kind != BoundaryKind::periodic) return;
  require(size.x() >= 2.0 * range && size.y() >= 2.0 * range, "Box",
          "a periodic box of " + format_number(size.x()) + " m x " + format_number(size.y()) +
              " m is too small for particles that interact up to " + format_number(range) +
              " m apart: each side must be at least " + format_number(2.0 * range) +
              " m so that only the nearest image can touch");
}

}  // namespace polydem
