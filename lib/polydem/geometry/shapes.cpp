#include "polydem/geometry/shapes.hpp"

#include "polydem/core/error.hpp"
#include "polydem/geometry/disc.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace polydem {

namespace {
bool positive_finite(double x) { return std::isfinite(x) && x > 0.0; }
}  // namespace

Disc::Disc(double radius) : radius_(radius) {
  require(positive_finite(radius), "Disc",
          "radius " + format_number(radius) + " m must be finite and > 0");
  // The moment of inertia is a fourth power of it.
  require(radius >= 1e-50 && radius <= 1e50, "Disc",
          "radius " + format_number(radius) + " m is out of range; allowed: 1e-50 to 1e50 m (the moment of inertia, "
          "a fourth power of it, would round to zero or overflow)");
}

double Disc::moment_of_inertia(double areal_density) const {
  require(positive_finite(areal_density), "Disc::moment_of_inertia",
          "areal density " + format_number(areal_density) + " kg/m^2 must be finite and > 0");
  return areal_density * second_moment();
}

ConvexPolygon rectangle(double length, double width) {
  require(positive_finite(length) && positive_finite(width), "rectangle",
          "length " + format_number(length) + " m and width " + format_number(width) +
              " m must both be finite and > 0");
  const double hx = 0.5 * length, hy = 0.5 * width;
  const std::array<Vec2, 4> v{Vec2(-hx, -hy), Vec2(hx, -hy), Vec2(hx, hy), Vec2(-hx, hy)};
  return ConvexPolygon(v);
}

ConvexPolygon paper_rectangle(double aspect_ratio) {
  require(std::isfinite(aspect_ratio) && aspect_ratio >= 1.0, "paper_rectangle",
          "aspect ratio d = " + format_number(aspect_ratio) +
              " is not allowed: the paper's rectangles are 1 x d with d finite and >= 1");
  return rectangle(aspect_ratio, 1.0);
}

ConvexPolygon regular_polygon(int n, double circumradius) {
  require(n >= 3 && n <= ConvexPolygon::kMaxVertices, "regular_polygon",
          "n = " + std::to_string(n) + " vertices is not allowed: it must be 3 to " +
              std::to_string(ConvexPolygon::kMaxVertices));
  require(positive_finite(circumradius), "regular_polygon",
          "circumradius " + format_number(circumradius) + " m must be finite and > 0");
  std::vector<Vec2> v(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / n;
    v[static_cast<std::size_t>(k)] = circumradius * Vec2(std::cos(a), std::sin(a));
  }
  return ConvexPolygon(v);
}

}  // namespace polydem
