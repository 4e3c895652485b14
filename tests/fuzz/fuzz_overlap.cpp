// libFuzzer target: the polygon overlap on random convex polygons and poses.
// Properties checked on every input (a violation aborts, which libFuzzer
// reports with the input):
//   - no NaN or infinity in a touching contact's area, depth or normal;
//   - symmetry: collide(a, b) and collide(b, a) agree on touching and area,
//     with opposite normals (when the overlap is not vanishingly thin and
//     the normal is defined: not both centroids in one point);
//   (tolerances: round-off of areas scales with the squared size)
//   - the area is no larger than either polygon's;
//   - the normal has unit length.
// Inputs that do not form a valid convex polygon are skipped (the
// constructor refusing them is tested elsewhere).
#include "polydem/core/error.hpp"
#include "polydem/geometry/shape.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

using namespace polydem;

namespace {

struct Bytes {
  const std::uint8_t* p;
  std::size_t n;
  double unit() {  // [0, 1) from two bytes; 0 when exhausted
    if (n < 2) return 0.0;
    const unsigned v = p[0] | (p[1] << 8);
    p += 2;
    n -= 2;
    return v / 65536.0;
  }
};

// Convex hull (monotone chain) of the points: counter-clockwise, no collinear.
std::vector<Vec2> hull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
  std::vector<Vec2> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 1] - h[k - 2], pts[i - 1] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

// Prints the case (to rebuild it in a unit test) and aborts.
struct Case {
  const ConvexPolygon* poly[2];
  Pose pose[2];
  ContactGeometry g, h;
};

[[noreturn]] void fail(const Case& c, const char* what) {
  std::fprintf(stderr, "fuzz_overlap: %s\n", what);
  for (int s = 0; s < 2; ++s) {
    std::fprintf(stderr, "  polygon %c:", "ab"[s]);
    for (int v = 0; v < c.poly[s]->size(); ++v)
      std::fprintf(stderr, " (%.17g, %.17g)", c.poly[s]->vertex(v).x(), c.poly[s]->vertex(v).y());
    std::fprintf(stderr, "\n  pose %c: %.17g %.17g %.17g\n", "ab"[s], c.pose[s].position.x(), c.pose[s].position.y(),
                 c.pose[s].angle);
  }
  for (const ContactGeometry* k : {&c.g, &c.h})
    std::fprintf(stderr, "  touching %d area %.17g depth %.17g normal (%.17g, %.17g) source %s crossings %d chord %.17g\n",
                 k->touching, k->area, k->depth, k->normal.x(), k->normal.y(), to_string(k->normal_source), k->crossings,
                 k->chord_length);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  std::vector<ConvexPolygon> polys;
  for (int s = 0; s < 2; ++s) {
    const int count = 3 + static_cast<int>(in.unit() * 10);
    const double scale = std::pow(10.0, 3.0 * in.unit() - 1.5);  // 0.03 to 30 m
    const double aspect = 1.0 + 9.0 * in.unit();
    std::vector<Vec2> pts;
    for (int k = 0; k < count; ++k) pts.emplace_back(scale * aspect * (in.unit() - 0.5), scale * (in.unit() - 0.5));
    try {
      polys.emplace_back(hull(pts));
    } catch (const InvalidArgument&) {
      return 0;
    }
  }
  const double reach = polys[0].bounding_radius() + polys[1].bounding_radius();
  const Pose pa(0.0, 0.0, 2 * M_PI * in.unit());
  const Pose pb(reach * (2 * in.unit() - 1), reach * (2 * in.unit() - 1), 2 * M_PI * in.unit());
  const Shape a(polys[0]), b(polys[1]);
  const ContactGeometry g = collide(a, pa, b, pb);
  const ContactGeometry h = collide(b, pb, a, pa);
  const Case c{{&polys[0], &polys[1]}, {pa, pb}, g, h};
  if (g.touching != h.touching) fail(c, "touching is not symmetric");
  if (!g.touching) return 0;
  if (!std::isfinite(g.area) || !std::isfinite(g.depth) || !g.normal.allFinite()) fail(c, "non-finite contact");
  // Round-off in an area scales with the square of the coordinates (a thin
  // sliver has a small area but long edges), hence reach^2 in the slack.
  const double amin = std::min(polys[0].area(), polys[1].area());
  const double slack = 1e-12 * reach * reach + 1e-10 * g.area;
  if (g.area < -slack || g.area > amin + slack) fail(c, "area out of [0, min area]");
  if (std::abs(g.area - h.area) > slack) fail(c, "area is not symmetric");
  if (std::abs(g.normal.norm() - 1.0) > 1e-9) fail(c, "normal is not a unit vector");
  // Coincident centroids with one body inside the other leave the normal
  // undefined; it is then body i's x axis by definition (contact_geometry.hpp),
  // which is not antisymmetric: that case is exempt.
  // A chord that is a tiny fraction of the polygons' size (a nearly
  // centrally symmetric overlap, as of a thin polygon and its point
  // reflection, whose area is stationary under translation) is mostly
  // round-off of near-parallel crossings: its direction carries an error of
  // about eps * perimeter / |chord|, and the two orders may also choose
  // different fallbacks. Such normals are ill-conditioned and exempt below
  // 1e-6 of the smaller perimeter (fuzz findings of session 5; such overlaps
  // are far beyond the deep-overlap guard of a simulation).
  double perimeter = INFINITY;
  for (const ConvexPolygon* q : c.poly) {
    double p = 0.0;
    for (int v = 0; v < q->size(); ++v) p += (q->vertex((v + 1) % q->size()) - q->vertex(v)).norm();
    perimeter = std::min(perimeter, p);
  }
  const bool conditioned = std::min(g.chord_length, h.chord_length) > 1e-6 * perimeter;
  const bool defined = g.normal_source != NormalSource::body_axis && h.normal_source != NormalSource::body_axis;
  if (defined && conditioned && g.area > 1e-6 * reach * reach && (g.normal + h.normal).norm() > 1e-6)
    fail(c, "normals are not opposite");
  return 0;
}
