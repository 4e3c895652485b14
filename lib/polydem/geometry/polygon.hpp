// ConvexPolygon: a validated convex polygon in its body frame.
//
// The vertices are counter-clockwise and the body-frame origin is the
// polygon's centroid (the constructor moves them there and remembers by how
// much). Edge k runs from vertex k to vertex k+1; its outward unit normal and
// its offset (normal . vertex k) are stored so that half-plane tests cost one
// dot product. The object is pure geometry: it knows nothing of mass, only of
// area, and the moment of inertia is asked for with an areal density.
#pragma once

#include "polydem/core/types.hpp"

#include <span>
#include <vector>

namespace polydem {

/// A convex polygon in its body frame, centred on its centroid (above).
class ConvexPolygon {
 public:
  /// Most vertices a polygon may have. Voronoi cells have about 6, the
  /// paper's rectangles 4; the cap keeps the clipping buffers on the stack.
  static constexpr int kMaxVertices = 32;

  /// Validates and stores the polygon. Throws InvalidArgument, naming the
  /// offending vertex, unless: 3 <= count <= kMaxVertices; every coordinate is
  /// finite; the vertices run counter-clockwise; every turn is strictly
  /// convex (no repeated or collinear vertices, judged relative to the
  /// polygon's size: |cross| > 1e-12 * size^2 for each turn).
  explicit ConvexPolygon(std::span<const Vec2> vertices);

  /// The number of vertices.
  int size() const { return static_cast<int>(vertices_.size()); }
  /// Vertex k [m], body frame, counter-clockwise order.
  const Vec2& vertex(int k) const { return vertices_[static_cast<std::size_t>(k)]; }
  /// All vertices [m], body frame, counter-clockwise.
  std::span<const Vec2> vertices() const { return vertices_; }
  /// Outward unit normal of edge k (vertex k to vertex k+1).
  std::span<const Vec2> normals() const { return normals_; }
  /// normal(k) . vertex(k): the edge's line is {x : normal . x = offset}.
  std::span<const double> offsets() const { return offsets_; }

  /// Area [m^2].
  double area() const { return area_; }
  /// Polar second moment of area about the centroid, integral of |r|^2 dA [m^4].
  double second_moment() const { return polar_moment_; }
  /// Moment of inertia about the centroid [kg m^2] for an areal density [kg/m^2].
  double moment_of_inertia(double areal_density) const;
  /// Largest distance from the centroid to a vertex [m].
  double bounding_radius() const { return bounding_radius_; }
  /// Angle of the long principal axis in the body frame [rad], in (-pi/2, pi/2]:
  /// the direction in which the area is most spread out. 0 for shapes with
  /// no preferred axis (squares, regular polygons), where it is not defined.
  double principal_axis_angle() const { return principal_angle_; }
  /// Where the input's centroid was in the input's coordinates [m]: the
  /// amount the constructor subtracted from every vertex.
  const Vec2& input_centroid() const { return input_centroid_; }
  /// Whether the polygon is exactly point-symmetric about its centroid, as
  /// stored: an even number of vertices with vertex k + n/2 = -vertex k,
  /// normal k + n/2 = -normal k and equal offsets, bit for bit (rectangles
  /// and regular polygons with an even count centred as given). The narrow
  /// phase then projects on half the axes and negates, which gives the same
  /// numbers as projecting on all of them.
  bool symmetric() const { return symmetric_; }

 private:
  std::vector<Vec2> vertices_;
  std::vector<Vec2> normals_;
  std::vector<double> offsets_;
  double area_ = 0.0;
  double polar_moment_ = 0.0;
  double bounding_radius_ = 0.0;
  double principal_angle_ = 0.0;
  bool symmetric_ = false;
  Vec2 input_centroid_ = Vec2::Zero();
};

/// World-frame vertices of polygon p at pose (for drawing, tests and references).
std::vector<Vec2> world_vertices(const ConvexPolygon& p, const Pose& pose);

/// Signed area of a closed vertex loop by the shoelace formula, taken about
/// the first vertex to limit cancellation [m^2]. Positive when counter-clockwise.
double signed_area(std::span<const Vec2> loop);

}  // namespace polydem
