#include "polydem/geometry/polygon.hpp"

#include "polydem/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace polydem {

namespace {

const char* const kWhere = "ConvexPolygon";

std::string vertex_name(std::size_t k) { return "vertex " + std::to_string(k); }

}  // namespace

double signed_area(std::span<const Vec2> loop) {
  const std::size_t n = loop.size();
  if (n < 3) return 0.0;
  double twice = 0.0;
  const Vec2 o = loop[0];
  for (std::size_t k = 1; k + 1 < n; ++k) twice += cross(loop[k] - o, loop[k + 1] - o);
  return 0.5 * twice;
}

ConvexPolygon::ConvexPolygon(std::span<const Vec2> in) {
  const std::size_t n = in.size();
  require(n >= 3 && n <= static_cast<std::size_t>(kMaxVertices), kWhere,
          "a polygon needs 3 to " + std::to_string(kMaxVertices) + " vertices, got " +
              std::to_string(n));
  for (std::size_t k = 0; k < n; ++k)
    require(std::isfinite(in[k].x()) && std::isfinite(in[k].y()), kWhere,
            vertex_name(k) + " has a coordinate that is NaN or infinite; all must be finite");
  // The inertia multiplies four lengths: beyond 1e50 m it could overflow.
  constexpr double kLargest = 1e50;
  for (std::size_t k = 0; k < n; ++k)
    require(std::abs(in[k].x()) <= kLargest && std::abs(in[k].y()) <= kLargest, kWhere,
            vertex_name(k) + " (" + format_number(in[k].x()) + ", " + format_number(in[k].y()) +
                ") m is too far out; coordinates must be within 1e50 m (the moment of inertia, a fourth "
                "power of the lengths, would overflow)");

  // Size of the input, for relative tests.
  double size = 0.0;
  auto length = [](const Vec2& d) { return std::hypot(d.x(), d.y()); };  // no underflow of the squares
  for (std::size_t k = 0; k < n; ++k) size = std::max(size, length(in[k] - in[0]));
  require(size > 0.0, kWhere, "all vertices coincide; a polygon needs a positive area");
  // Its area and inertia (second and fourth powers) would underflow.
  require(size >= 1e-50, kWhere,
          "the polygon is " + format_number(size) + " m across; it must be at least 1e-50 m (its area and moment "
          "of inertia would round to zero)");

  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& a = in[k];
    const Vec2& b = in[(k + 1) % n];
    require(b != a, kWhere, vertex_name(k) + " and " + vertex_name((k + 1) % n) + " coincide; vertices must be distinct");
    require(length(b - a) > 1e-12 * size, kWhere,
            vertex_name(k) + " and " + vertex_name((k + 1) % n) + " are " + format_number(length(b - a)) +
                " m apart, less than 1e-12 of the polygon's size (" + format_number(size) +
                " m); an edge must be longer than that");
  }
  // A convex loop turns once: reject star-shaped self-crossing loops (their
  // turning angles sum to a multiple of 2 pi above 2 pi).
  double turning = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 e0 = in[k] - in[(k + n - 1) % n];
    const Vec2 e1 = in[(k + 1) % n] - in[k];
    turning += std::atan2(cross(e0, e1), e0.dot(e1));
  }
  require(std::abs(turning) < 2.0 * M_PI + 1e-6, kWhere,
          "the boundary winds around more than once; a convex polygon winds exactly once");

  // A boundary that crosses itself (a bow tie) is neither orientation:
  // say so before the orientation test would call it clockwise.
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 2; b < n; ++b) {
      if (a == 0 && b == n - 1) continue;  // neighbours through vertex 0
      const Vec2 p = in[a], r = in[(a + 1) % n] - p, q = in[b], t = in[(b + 1) % n] - q;
      const double d = cross(r, t);
      if (d == 0.0) continue;
      const double u = cross(q - p, t) / d, w = cross(q - p, r) / d;
      require(!(u > 0.0 && u < 1.0 && w > 0.0 && w < 1.0), kWhere,
              "the edges " + vertex_name(a) + "-" + std::to_string((a + 1) % n) + " and " + vertex_name(b) + "-" +
                  std::to_string((b + 1) % n) + " cross: the boundary crosses itself, so it is not a convex polygon "
                  "(list the vertices in order around it, counter-clockwise)");
    }
  const double area_in = signed_area(in);
  require(std::abs(area_in) > 1e-12 * size * size, kWhere,
          "the vertices lie on one line (signed area " + format_number(area_in) + " m^2); a polygon needs a positive area");
  require(area_in > 0.0, kWhere,
          "the vertices run clockwise (signed area " + format_number(area_in) +
              "); they must run counter-clockwise");
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& a = in[(k + n - 1) % n];
    const Vec2& b = in[k];
    const Vec2& c = in[(k + 1) % n];
    const double turn = cross(b - a, c - b);
    require(turn > 1e-12 * size * size, kWhere,
            turn > -1e-12 * size * size
                ? vertex_name(k) + " is collinear with its neighbours; remove it"
                : vertex_name(k) + " is a reflex (inward) corner; the polygon must be convex");
  }
  // Centroid (area-weighted), computed about vertex 0 for accuracy.
  const Vec2 o = in[0];
  Vec2 c = Vec2::Zero();
  double twice_area = 0.0;
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const Vec2 p = in[k] - o;
    const Vec2 q = in[k + 1] - o;
    const double w = cross(p, q);
    twice_area += w;
    c += w * (p + q);
  }
  c /= 3.0 * twice_area;
  input_centroid_ = o + c;

  vertices_.resize(n);
  for (std::size_t k = 0; k < n; ++k) vertices_[k] = (in[k] - o) - c;
  area_ = signed_area(vertices_);

  // Second moments about the centroid: sums over triangles (0, v_k, v_k+1).
  double ixx = 0.0, iyy = 0.0, ixy = 0.0;
  normals_.resize(n);
  offsets_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& p = vertices_[k];
    const Vec2& q = vertices_[(k + 1) % n];
    const double w = cross(p, q);
    ixx += w * (p.y() * p.y() + p.y() * q.y() + q.y() * q.y());  // integral of y^2
    iyy += w * (p.x() * p.x() + p.x() * q.x() + q.x() * q.x());  // integral of x^2
    ixy += w * (2.0 * p.x() * p.y() + p.x() * q.y() + q.x() * p.y() + 2.0 * q.x() * q.y());
    const Vec2 e = q - p;
    normals_[k] = perp_cw(e).normalized();
    offsets_[k] = normals_[k].dot(p);
    bounding_radius_ = std::max(bounding_radius_, p.norm());
  }
  ixx /= 12.0;
  iyy /= 12.0;
  ixy /= 24.0;
  polar_moment_ = ixx + iyy;
  // Covariance of the area: [[iyy, ixy], [ixy, ixx]] (x^2, xy, y^2 integrals).
  // Its major eigenvector is the long axis; equal eigenvalues mean none.
  const double spread = std::hypot(iyy - ixx, 2.0 * ixy);
  principal_angle_ = spread > 1e-12 * polar_moment_ ? 0.5 * std::atan2(2.0 * ixy, iyy - ixx) : 0.0;
  if (principal_angle_ <= -M_PI / 2) principal_angle_ += M_PI;
  symmetric_ = n % 2 == 0;
  for (std::size_t k = 0; symmetric_ && k < n / 2; ++k) {
    const std::size_t m = k + n / 2;
    symmetric_ = vertices_[m] == -vertices_[k] && normals_[m] == -normals_[k] && offsets_[m] == offsets_[k];
  }
}

double ConvexPolygon::moment_of_inertia(double areal_density) const {
  require(std::isfinite(areal_density) && areal_density > 0.0, "ConvexPolygon::moment_of_inertia",
          "areal density " + format_number(areal_density) + " kg/m^2 must be finite and > 0");
  return areal_density * polar_moment_;
}

std::vector<Vec2> world_vertices(const ConvexPolygon& p, const Pose& pose) {
  const Rot r = Rot::from_angle(pose.angle);
  std::vector<Vec2> out;
  out.reserve(p.vertices().size());
  for (const Vec2& v : p.vertices()) out.push_back(pose.position + r.apply(v));
  return out;
}

}  // namespace polydem
