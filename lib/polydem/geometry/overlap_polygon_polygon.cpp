#include "polydem/geometry/overlap_polygon_polygon.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace polydem {

namespace {

constexpr int kMax = ConvexPolygon::kMaxVertices;

// The pair in a's body frame: b's rotation and centroid relative to a, and
// b's vertices there, kept as separate x and y arrays (scalar arithmetic in
// the hot loops: building 2-vectors lane by lane stalls on store forwarding).
// Only differences of world positions enter, so a pair far from the origin
// is as accurate as one at it.
struct LocalPair {
  Rot ra;                            // a's rotation (world)
  Vec2 t;                            // b's centroid in a's frame
  Rot rel;                           // b's rotation in a's frame
  std::array<double, kMax> bx, by;   // b's vertices in a's frame
  int nb = 0;
};

void make_local(const ConvexPolygon& b, const Transform& xa, const Transform& xb, LocalPair& lp) {
  lp.ra = xa.rotation;
  lp.rel = lp.ra.relative(xb.rotation);
  lp.t = lp.ra.apply_inverse(xb.position - xa.position);
  lp.nb = b.size();
  const double c = lp.rel.c, sn = lp.rel.s, tx = lp.t.x(), ty = lp.t.y();
  const Vec2* v = b.vertices().data();
  for (int k = 0; k < lp.nb; ++k) {
    const double x = v[k].x(), y = v[k].y();
    lp.bx[k] = tx + (c * x - sn * y);
    lp.by[k] = ty + (sn * x + c * y);
  }
}

// Max over a's edges of the separation of b's vertices, and the same with the
// roles exchanged: the separating axis test. > 0 means separated. With
// early_exit the first positive gap found is returned (enough to reject).
// If cutting is given, bit e is set when a's edge line e comes within snap
// of b's interior, i.e. when clipping b by it can change anything.
//
// Point-symmetric polygons (ConvexPolygon::symmetric) are projected on half
// their axes: along -n the projections are the negated ones along n, and
// negation is exact in floating point (products and sums of negated
// operands round to the negated result), so the extremes along axis
// e + n/2 are those along axis e, negated and exchanged; for a symmetric a,
// the least projection of its vertices on any axis is minus the largest
// |projection| of its first half. Every axis is still visited in order
// with the same early exit, so the gap, the mask and the early return are
// those of the plain loops (up to the sign of a zero, which no test reads).
//
// NA, NB > 0 fix the vertex counts at compile time for two point-symmetric
// polygons (two rectangles: every loop unrolled); 0 reads them at run time.
// The arithmetic is the same either way, so are the results.
template <int NA, int NB>
double sat_gap_local(const ConvexPolygon& a, const ConvexPolygon& b, const LocalPair& lp,
                     bool early_exit, double snap = 0.0, std::uint64_t* cutting = nullptr) {
  static_assert((NA == 0) == (NB == 0), "both counts fixed or neither");
  constexpr bool fixed = NA > 0;
  double gap = -std::numeric_limits<double>::infinity();
  const Vec2* an = a.normals().data();
  const double* ao = a.offsets().data();
  const int na = fixed ? NA : a.size(), nb = fixed ? NB : lp.nb;
  const bool sym_a = fixed || a.symmetric(), sym_b = fixed || b.symmetric();
  const int ha = sym_a ? na / 2 : na;
  std::uint64_t mask = 0;
  std::array<double, kMax> lo_a, hi_a;  // a's first ha axes: extremes of b's projections
  for (int e = 0; e < na; ++e) {
    double lo, hi;
    if (e < ha) {
      const double nx = an[e].x(), ny = an[e].y();
      lo = nx * lp.bx[0] + ny * lp.by[0];
      hi = lo;
      for (int k = 1; k < nb; ++k) {
        const double s = nx * lp.bx[k] + ny * lp.by[k];
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
      lo_a[e] = lo;
      hi_a[e] = hi;
    } else {
      lo = -hi_a[e - ha];
      hi = -lo_a[e - ha];
    }
    gap = std::max(gap, lo - ao[e]);
    mask |= std::uint64_t{hi >= ao[e] - snap} << e;
    if (early_exit && gap > 0.0) return gap;
  }
  if (cutting) *cutting |= mask;
  const Vec2* bn = b.normals().data();
  const Vec2* av = a.vertices().data();
  const double c = lp.rel.c, sn = lp.rel.s;
  const int hb = sym_b ? nb / 2 : nb;
  const int va = sym_a ? na / 2 : na;  // a's vertices to project
  std::array<double, kMax> hi_b;  // b's first hb axes: the largest projection of a's vertices
  for (int e = 0; e < nb; ++e) {
    double nx, ny, lo;
    if (e < hb) {
      const double mx = bn[e].x(), my = bn[e].y();
      nx = c * mx - sn * my;
      ny = sn * mx + c * my;
      if (va < na) {
        double m = std::abs(nx * av[0].x() + ny * av[0].y());
        for (int k = 1; k < va; ++k) m = std::max(m, std::abs(nx * av[k].x() + ny * av[k].y()));
        lo = -m;
        hi_b[e] = m;
      } else {
        lo = nx * av[0].x() + ny * av[0].y();
        double hi = lo;
        for (int k = 1; k < na; ++k) {
          const double s = nx * av[k].x() + ny * av[k].y();
          lo = std::min(lo, s);
          hi = std::max(hi, s);
        }
        hi_b[e] = hi;
      }
    } else {
      const double mx = bn[e - hb].x(), my = bn[e - hb].y();
      nx = -(c * mx - sn * my);
      ny = -(sn * mx + c * my);
      lo = -hi_b[e - hb];
    }
    const double off = nx * lp.bx[e] + ny * lp.by[e];
    gap = std::max(gap, lo - off);
    if (early_exit && gap > 0.0) return gap;
  }
  return gap;
}

using detail::ClipLoop;

struct Crossings {
  int count = 0;
  std::array<Vec2, ClipLoop::kCapacity> p;
};

// Crossing points of the intersection's boundary (see the header). Edges
// shorter than min_len are ignored, so round-off duplicates are not crossings.
//
// Branch-free over the edges (the owners of random pairs defeat a branch
// predictor): runs of equal owner are kept as arrays, and every write goes
// either to its place or to a scratch slot past the end.
void find_crossings(const ClipLoop& cp, double min_len, Crossings& out) {
  out.count = 0;
  constexpr int kScratch = ClipLoop::kCapacity;
  std::array<double, ClipLoop::kCapacity + 1> fx, fy, tx, ty;  // each run's ends
  std::array<unsigned, ClipLoop::kCapacity + 1> ow;            // its owner
  const double min2 = min_len * min_len;
  int nr = 0;
  unsigned last = 0;  // the last run's owner (0: no run yet)
  for (int k = 0; k < cp.count; ++k) {
    const double dx = cp.x[k + 1] - cp.x[k], dy = cp.y[k + 1] - cp.y[k];
    const bool counts = !(dx * dx + dy * dy <= min2);
    const unsigned o = cp.owner[k];
    const bool starts = counts & (o != last);
    const int from = starts ? nr : kScratch;
    fx[from] = cp.x[k];
    fy[from] = cp.y[k];
    ow[from] = o;
    const int to = counts ? nr - 1 + static_cast<int>(starts) : kScratch;
    tx[to] = cp.x[k + 1];
    ty[to] = cp.y[k + 1];
    nr += static_cast<int>(starts);
    last = counts ? o : last;
  }
  if (nr > 1 && ow[nr - 1] == ow[0]) {  // the loop closes inside a run
    fx[0] = fx[nr - 1];
    fy[0] = fy[nr - 1];
    --nr;
  }
  if (nr < 2) return;
  constexpr unsigned both = static_cast<unsigned>(EdgeOwner::both);
  int count = 0;
  for (int r = 0; r < nr; ++r) {
    const unsigned prev = ow[r == 0 ? nr - 1 : r - 1], cur = ow[r], next = ow[r + 1 == nr ? 0 : r + 1];
    const bool on_both = cur == both;
    // A run on both boundaries between two different owners: its middle; a
    // run followed by the other polygon's: its end.
    const bool crossing = on_both ? prev != next : ((next != both) & (next != cur));
    out.p[count] = on_both ? Vec2(0.5 * (fx[r] + tx[r]), 0.5 * (fy[r] + ty[r])) : Vec2(tx[r], ty[r]);
    count += static_cast<int>(crossing);
  }
  out.count = count;
}

// Largest cross-section of the convex polygon cp along direction n: the
// longest segment parallel to n inside it. Along the tangent coordinate s the
// section length is concave and piecewise linear, so its maximum sits at a
// vertex; the two boundary chains between the extreme vertices in s are
// walked together (O(count)).
double max_thickness(const ClipLoop& cp, const Vec2& n) {
  const int m = cp.count;
  if (m < 3) return 0.0;
  std::array<double, ClipLoop::kCapacity> s, h;  // NOLINT: filled below
  int lo = 0, hi = 0;
  for (int k = 0; k < m; ++k) {
    s[k] = n.y() * cp.x[k] - n.x() * cp.y[k];  // -perp_ccw(n) . v
    h[k] = n.x() * cp.x[k] + n.y() * cp.y[k];
    if (s[k] < s[lo]) lo = k;
    if (s[k] > s[hi]) hi = k;
  }
  if (s[hi] - s[lo] <= 0.0) return 0.0;
  // Chain A runs lo -> hi forwards, chain B lo -> hi backwards; both have
  // non-decreasing s (convexity). Height of a chain at s by interpolation.
  auto next = [m](int k, int dir) {
    k += dir;
    return k == m ? 0 : (k < 0 ? m - 1 : k);
  };
  int a = lo, b = lo;
  double best = 0.0;
  while (a != hi || b != hi) {
    const int an = next(a, +1), bn = next(b, -1);
    // Advance the chain whose next vertex comes first in s.
    const bool step_a = (a != hi) && (b == hi || s[an] <= s[bn]);
    int k, j, jn;  // the new vertex k on one chain; segment j -> jn on the other
    if (step_a) { a = an; k = a; j = b; jn = bn; }
    else        { b = bn; k = b; j = a; jn = an; }
    const double span = s[jn] - s[j];
    const double t = span > 0.0 ? std::clamp((s[k] - s[j]) / span, 0.0, 1.0) : 0.0;
    best = std::max(best, std::abs(h[k] - (h[j] + t * (h[jn] - h[j]))));
  }
  return best;
}

// The full narrow phase in a's frame. Returns false (and leaves `c` as not
// touching) when the polygons do not overlap with positive area.
bool overlap_local(const ConvexPolygon& a, const ConvexPolygon& b, const LocalPair& lp,
                   const GeometryTolerances& tol, ContactGeometry& c, ClipLoop& cp,
                   Crossings& xs) {
  const double scale = std::max(a.bounding_radius(), b.bounding_radius());
  const double snap = tol.line_snap * scale;
  std::uint64_t cutting = 0;
  // The first axis found separating: a lower bound on the distance (the
  // normals are unit vectors).
  const bool boxes = a.size() == 4 && b.size() == 4 && a.symmetric() && b.symmetric();
  const double gap = boxes ? sat_gap_local<4, 4>(a, b, lp, true, snap, &cutting)
                           : sat_gap_local<0, 0>(a, b, lp, true, snap, &cutting);
  if (gap > 0.0) {
    c.gap = gap;
    return false;
  }
  detail::clip_loop_convex(a.normals(), a.offsets(), lp.bx.data(), lp.by.data(), lp.nb, snap, cp, cutting);
  const int m = cp.count;
  if (m < 3) return false;

  // The area by the shoelace formula about the first vertex (as
  // signed_area), and the chord vector: a's share of the boundary, edges on
  // both counting half. The weights 0 (second), 1 (first), 1/2 (both) are
  // indexed by the owner bits; multiplying by 1 and adding 0 are exact, so
  // this is the plain sum of a's edges.
  static constexpr std::array<double, 4> kShare = {0.0, 1.0, 0.0, 0.5};
  const double ox = cp.x[0], oy = cp.y[0];
  double twice = 0.0;
  for (int k = 1; k + 1 < m; ++k)
    twice += (cp.x[k] - ox) * (cp.y[k + 1] - oy) - (cp.y[k] - oy) * (cp.x[k + 1] - ox);
  const double area = 0.5 * twice;
  if (!(area > 0.0)) return false;
  double cx = 0.0, cy = 0.0;
  for (int k = 0; k < m; ++k) {
    const double w = kShare[cp.owner[k]];
    cx += w * (cp.x[k + 1] - cp.x[k]);
    cy += w * (cp.y[k + 1] - cp.y[k]);
  }
  const Vec2 chord(cx, cy);

  find_crossings(cp, tol.edge_min * scale, xs);

  Vec2 n;
  const double len = chord.norm();
  if (len > tol.chord_min * scale) {
    n = perp_cw(chord) / len;
    c.normal_source = NormalSource::chord;
  } else if (lp.t.norm() > tol.chord_min * scale) {
    n = lp.t.normalized();
    c.normal_source = NormalSource::center_line;
  } else {
    n = Vec2(1.0, 0.0);
    c.normal_source = NormalSource::body_axis;
  }

  // The contact point: the crossings' mean, or without crossings (one
  // polygon inside the other) the overlap's centroid.
  Vec2 point = Vec2::Zero();
  if (xs.count > 0) {
    for (int k = 0; k < xs.count; ++k) point += xs.p[k];
    point /= xs.count;
  } else {
    double tw = 0.0;
    const Vec2 o(ox, oy);
    for (int k = 0; k < m; ++k) {
      const Vec2 p(cp.x[k], cp.y[k]), q(cp.x[k + 1], cp.y[k + 1]);
      const double w = cross(p - o, q - o);
      tw += w;
      point += w * ((p - o) + (q - o));
    }
    point = o + point / (3.0 * tw);
  }
  c.touching = true;
  c.area = area;
  c.depth = max_thickness(cp, n);
  c.normal = lp.ra.apply(n);
  c.tangent = perp_ccw(c.normal);
  c.arm_i = lp.ra.apply(point);
  c.arm_j = lp.ra.apply(point - lp.t);
  c.chord_length = len;
  c.crossings = xs.count;
  return true;
}

bool bounding_circles_apart(const ConvexPolygon& a, const Vec2& pa, const ConvexPolygon& b,
                            const Vec2& pb) {
  const double r = a.bounding_radius() + b.bounding_radius();
  return (pb - pa).squaredNorm() >= r * r;
}

}  // namespace

ContactGeometry overlap_polygon_polygon(const ConvexPolygon& a, const Transform& xa,
                                        const ConvexPolygon& b, const Transform& xb,
                                        const GeometryTolerances& tol) {
  ContactGeometry c;
  if (bounding_circles_apart(a, xa.position, b, xb.position)) {
    c.gap = (xb.position - xa.position).norm() - a.bounding_radius() - b.bounding_radius();
    return c;
  }
  LocalPair lp;
  make_local(b, xa, xb, lp);
  ClipLoop cp;
  Crossings xs;
  if (!overlap_local(a, b, lp, tol, c, cp, xs)) return ContactGeometry{.gap = c.gap};
  return c;
}

double separating_axis_gap(const ConvexPolygon& a, const Transform& xa, const ConvexPolygon& b,
                           const Transform& xb) {
  LocalPair lp;
  make_local(b, xa, xb, lp);
  return sat_gap_local<0, 0>(a, b, lp, false);
}

PolygonOverlapDetail overlap_polygon_polygon_detail(const ConvexPolygon& a, const Pose& pa,
                                                    const ConvexPolygon& b, const Pose& pb,
                                                    const GeometryTolerances& tol) {
  PolygonOverlapDetail d;
  LocalPair lp;
  make_local(b, Transform(pa), Transform(pb), lp);
  ClipLoop cp;
  Crossings xs;
  if (!overlap_local(a, b, lp, tol, d.contact, cp, xs)) {
    d.contact = ContactGeometry{};
    return d;
  }
  auto world = [&](const Vec2& p) { return Vec2(pa.position + lp.ra.apply(p)); };
  for (int k = 0; k < cp.count; ++k) {
    d.intersection.push_back(world(Vec2(cp.x[k], cp.y[k])));
    d.owners.push_back(static_cast<EdgeOwner>(cp.owner[k]));
  }
  for (int k = 0; k < xs.count; ++k) d.crossing_points.push_back(world(xs.p[k]));
  return d;
}

}  // namespace polydem
