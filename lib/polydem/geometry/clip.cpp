#include "polydem/geometry/clip.hpp"

#include <bit>
#include <cmath>

namespace polydem {

namespace detail {

// Inside means d <= 0. Points exactly on the line are kept as they are, and
// no intersection point is made for them, so no duplicates arise from ties.
//
// Branch-free (the sides of random pairs defeat a branch predictor): every
// candidate is written at index `kept` and counted only when kept (one slot
// past the last kept vertex may be written; the arrays have room for it).
// The cases, for edge a -> b with sides sa, sb of the line (-1, 0, +1):
//   sa <= 0, sb <= 0: a, owned as the edge (both when the edge lies on the line);
//   sa <  0, sb >  0: a, then the exit point (the clip line's run starts);
//   sa == 0, sb >  0: a, on the line, where the clip line's run starts;
//   sa >  0, sb <  0: the entry point, owned as the edge;
//   sa >  0, sb >= 0: nothing (b, if on the line, is emitted next).
// Owners are bits: first = 1, second = 2, both = 3 (first | second).
void clip_loop_half_plane(const ClipLoop& in, double nx, double ny, double c, double snap, ClipLoop& out) {
  const int m = in.count;
  out.count = 0;
  if (m == 0) return;
  auto distance = [&](int k) {
    const double s = (nx * in.x[k] + ny * in.y[k]) - c;
    return std::abs(s) <= snap ? 0.0 : s;
  };
  auto sign = [](double v) { return static_cast<int>(v > 0.0) - static_cast<int>(v < 0.0); };
  std::array<double, ClipLoop::kCapacity + 1> d;
  std::array<int, ClipLoop::kCapacity + 1> side;
  d[0] = distance(0);  // outside the loop, so that the closing copy reads a written value
  side[0] = sign(d[0]);
  for (int k = 1; k < m; ++k) {
    d[k] = distance(k);
    side[k] = sign(d[k]);
  }
  d[m] = d[0];
  side[m] = side[0];
  constexpr unsigned first = static_cast<unsigned>(EdgeOwner::first);
  int kept = 0;
  for (int k = 0; k < m; ++k) {
    const int sa = side[k], sb = side[k + 1];
    const unsigned own = in.owner[k];
    const unsigned on_a = static_cast<unsigned>(sa == 0);
    const unsigned leaves = on_a & static_cast<unsigned>(sb > 0);  // a on the line, b outside
    const unsigned along = on_a & static_cast<unsigned>(sb == 0);  // the edge on the line
    const unsigned own_a = (own | along) ^ (leaves * ((own | along) ^ first));
    out.x[kept] = in.x[k];
    out.y[kept] = in.y[k];
    out.owner[kept] = static_cast<std::uint8_t>(own_a);
    kept += static_cast<int>(sa <= 0);
    const unsigned exits = static_cast<unsigned>(sa < 0);
    const double t = d[k] / (d[k] - d[k + 1]);  // unused (and possibly 0/0) when not crossing
    out.x[kept] = in.x[k] + t * (in.x[k + 1] - in.x[k]);
    out.y[kept] = in.y[k] + t * (in.y[k + 1] - in.y[k]);
    out.owner[kept] = static_cast<std::uint8_t>(own ^ (exits * (own ^ first)));
    kept += static_cast<int>(sa * sb < 0);
  }
  out.count = kept;
  out.close();
}

void clip_loop_convex(std::span<const Vec2> first_normals, std::span<const double> first_offsets,
                      const double* x, const double* y, int count, double snap, ClipLoop& out,
                      std::uint64_t line_mask) {
  ClipLoop scratch;
  // Ping-pong between the two buffers so that the final one is `out`.
  const int lines = static_cast<int>(first_normals.size());
  if (lines < 64) line_mask &= (std::uint64_t{1} << lines) - 1;
  const bool odd = std::popcount(line_mask) % 2 == 1;
  ClipLoop* cur = odd ? &scratch : &out;
  ClipLoop* nxt = odd ? &out : &scratch;
  cur->count = count;
  for (int k = 0; k < count; ++k) {
    cur->x[k] = x[k];
    cur->y[k] = y[k];
    cur->owner[k] = static_cast<std::uint8_t>(EdgeOwner::second);
  }
  cur->close();
  for (std::uint64_t bits = line_mask; bits != 0; bits &= bits - 1) {
    const auto k = static_cast<std::size_t>(std::countr_zero(bits));
    clip_loop_half_plane(*cur, first_normals[k].x(), first_normals[k].y(), first_offsets[k], snap, *nxt);
    std::swap(cur, nxt);
    if (cur->count < 3) break;
  }
  if (cur != &out) out = *cur;
}

}  // namespace detail

namespace {

void to_loop(const ClipPolygon& in, detail::ClipLoop& out) {
  out.count = in.count;
  for (int k = 0; k < in.count; ++k) {
    out.x[k] = in.v[k].x();
    out.y[k] = in.v[k].y();
    out.owner[k] = static_cast<std::uint8_t>(in.owner[k]);
  }
  out.close();
}

void from_loop(const detail::ClipLoop& in, ClipPolygon& out) {
  out.count = in.count;
  for (int k = 0; k < in.count; ++k) {
    out.v[k] = Vec2(in.x[k], in.y[k]);
    out.owner[k] = static_cast<EdgeOwner>(in.owner[k]);
  }
}

}  // namespace

void clip_by_half_plane(const ClipPolygon& in, const Vec2& n, double c, double snap, ClipPolygon& out) {
  detail::ClipLoop a, b;
  to_loop(in, a);
  detail::clip_loop_half_plane(a, n.x(), n.y(), c, snap, b);
  from_loop(b, out);
}

void clip_convex(std::span<const Vec2> first_normals, std::span<const double> first_offsets,
                 const double* x, const double* y, int count, double snap, ClipPolygon& out,
                 std::uint64_t line_mask) {
  detail::ClipLoop loop;
  detail::clip_loop_convex(first_normals, first_offsets, x, y, count, snap, loop, line_mask);
  from_loop(loop, out);
}

}  // namespace polydem
