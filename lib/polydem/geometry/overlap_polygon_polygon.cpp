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
double sat_gap_local(const ConvexPolygon& a, const ConvexPolygon& b, const LocalPair& lp,
                     bool early_exit, double snap = 0.0, std::uint64_t* cutting = nullptr) {
  double gap = -std::numeric_limits<double>::infinity();
  const Vec2* an = a.normals().data();
  const double* ao = a.offsets().data();
  const int na = a.size(), nb = lp.nb;
  const int ha = a.symmetric() ? na / 2 : na;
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
    if (cutting && hi >= ao[e] - snap) *cutting |= std::uint64_t{1} << e;
    if (early_exit && gap > 0.0) return gap;
  }
  const Vec2* bn = b.normals().data();
  const Vec2* av = a.vertices().data();
  const double c = lp.rel.c, sn = lp.rel.s;
  const int hb = b.symmetric() ? nb / 2 : nb;
  const int va = a.symmetric() ? na / 2 : na;  // a's vertices to project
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

struct Crossings {
  int count = 0;
  std::array<Vec2, ClipPolygon::kCapacity> p;
};

// Crossing points of the intersection's boundary (see the header). Edges
// shorter than min_len are ignored, so round-off duplicates are not crossings.
void find_crossings(const ClipPolygon& cp, double min_len, Crossings& out) {
  out.count = 0;
  // Runs of equal owner over the edges that are long enough.
  struct Run { EdgeOwner owner; Vec2 from, to; };
  std::array<Run, ClipPolygon::kCapacity> runs;
  int nr = 0;
  for (int k = 0; k < cp.count; ++k) {
    const Vec2& a = cp.v[k];
    const Vec2& b = cp.v[k + 1 == cp.count ? 0 : k + 1];
    if ((b - a).squaredNorm() <= min_len * min_len) continue;
    if (nr > 0 && runs[nr - 1].owner == cp.owner[k]) {
      runs[nr - 1].to = b;
    } else {
      runs[nr++] = Run{cp.owner[k], a, b};
    }
  }
  if (nr > 1 && runs[nr - 1].owner == runs[0].owner) {  // the loop closes inside a run
    runs[0].from = runs[nr - 1].from;
    --nr;
  }
  if (nr < 2) return;
  for (int r = 0; r < nr; ++r) {
    const Run& prev = runs[(r + nr - 1) % nr];
    const Run& cur = runs[r];
    const Run& next = runs[(r + 1) % nr];
    if (cur.owner == EdgeOwner::both) {
      if (prev.owner != next.owner) out.p[out.count++] = 0.5 * (cur.from + cur.to);
    } else if (next.owner != EdgeOwner::both && next.owner != cur.owner) {
      out.p[out.count++] = cur.to;
    }
  }
}

// Largest cross-section of the convex polygon cp along direction n: the
// longest segment parallel to n inside it. Along the tangent coordinate s the
// section length is concave and piecewise linear, so its maximum sits at a
// vertex; the two boundary chains between the extreme vertices in s are
// walked together (O(count)).
double max_thickness(const ClipPolygon& cp, const Vec2& n) {
  const int m = cp.count;
  if (m < 3) return 0.0;
  std::array<double, ClipPolygon::kCapacity> s, h;  // NOLINT: filled below
  int lo = 0, hi = 0;
  for (int k = 0; k < m; ++k) {
    s[k] = n.y() * cp.v[k].x() - n.x() * cp.v[k].y();  // -perp_ccw(n) . v
    h[k] = n.dot(cp.v[k]);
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
                   const GeometryTolerances& tol, ContactGeometry& c, ClipPolygon& cp,
                   Crossings& xs) {
  const double scale = std::max(a.bounding_radius(), b.bounding_radius());
  const double snap = tol.line_snap * scale;
  std::uint64_t cutting = 0;
  // The first axis found separating: a lower bound on the distance (the
  // normals are unit vectors).
  const double gap = sat_gap_local(a, b, lp, true, snap, &cutting);
  if (gap > 0.0) {
    c.gap = gap;
    return false;
  }
  clip_convex(a.normals(), a.offsets(), lp.bx.data(), lp.by.data(), lp.nb, snap, cp, cutting);
  if (cp.count < 3) return false;
  const double area = signed_area(std::span<const Vec2>(cp.v.data(), cp.count));
  if (!(area > 0.0)) return false;

  // Chord vector: a's share of the boundary (ties half).
  Vec2 chord = Vec2::Zero();
  for (int k = 0; k < cp.count; ++k) {
    const Vec2& p = cp.v[k];
    const Vec2& q = cp.v[k + 1 == cp.count ? 0 : k + 1];
    if (cp.owner[k] == EdgeOwner::first) chord += q - p;
    else if (cp.owner[k] == EdgeOwner::both) chord += 0.5 * (q - p);
  }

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
    double twice = 0.0;
    const Vec2 o = cp.v[0];
    for (int k = 0; k < cp.count; ++k) {
      const Vec2& p = cp.v[k];
      const Vec2& q = cp.v[k + 1 == cp.count ? 0 : k + 1];
      const double w = cross(p - o, q - o);
      twice += w;
      point += w * ((p - o) + (q - o));
    }
    point = o + point / (3.0 * twice);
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
  ClipPolygon cp;
  Crossings xs;
  if (!overlap_local(a, b, lp, tol, c, cp, xs)) return ContactGeometry{.gap = c.gap};
  return c;
}

double separating_axis_gap(const ConvexPolygon& a, const Transform& xa, const ConvexPolygon& b,
                           const Transform& xb) {
  LocalPair lp;
  make_local(b, xa, xb, lp);
  return sat_gap_local(a, b, lp, false);
}

PolygonOverlapDetail overlap_polygon_polygon_detail(const ConvexPolygon& a, const Pose& pa,
                                                    const ConvexPolygon& b, const Pose& pb,
                                                    const GeometryTolerances& tol) {
  PolygonOverlapDetail d;
  LocalPair lp;
  make_local(b, Transform(pa), Transform(pb), lp);
  ClipPolygon cp;
  Crossings xs;
  if (!overlap_local(a, b, lp, tol, d.contact, cp, xs)) {
    d.contact = ContactGeometry{};
    return d;
  }
  auto world = [&](const Vec2& p) { return Vec2(pa.position + lp.ra.apply(p)); };
  for (int k = 0; k < cp.count; ++k) {
    d.intersection.push_back(world(cp.v[k]));
    d.owners.push_back(cp.owner[k]);
  }
  for (int k = 0; k < xs.count; ++k) d.crossing_points.push_back(world(xs.p[k]));
  return d;
}

}  // namespace polydem
