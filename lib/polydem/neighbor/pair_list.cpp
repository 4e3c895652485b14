#include "polydem/neighbor/pair_list.hpp"

#include "polydem/core/binary_io.hpp"
#include "polydem/core/error.hpp"
#include "polydem/core/permute.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace polydem {

namespace {

Vec2 separation(const Box& box, double dx, double dy) {
  const Vec2 d(dx, dy);
  return box.is_periodic() ? box.minimum_image(d) : d;
}

bool key_less(const CandidatePair& a, const CandidatePair& b) {
  return a.i != b.i ? a.i < b.i : a.j < b.j;
}

}  // namespace

std::vector<CandidatePair> brute_force_pairs(const Box& box, std::span<const double> x,
                                             std::span<const double> y,
                                             std::span<const double> radius, double skin,
                                             std::span<const std::uint8_t> ghost) {
  std::vector<CandidatePair> out;
  const std::size_t n = x.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!ghost.empty() && ghost[i] && ghost[j]) continue;
      const double r = radius[i] + radius[j] + skin;
      if (separation(box, x[j] - x[i], y[j] - y[i]).squaredNorm() < r * r)
        out.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), 0.0, false});
    }
  return out;
}

void cell_list_pairs(const Box& box, std::span<const double> x, std::span<const double> y,
                     std::span<const double> radius, double skin,
                     std::vector<CandidatePair>& out, std::span<const std::uint8_t> ghost) {
  out.clear();
  const std::size_t n = x.size();
  if (n < 2) return;
  double rmax = 0.0;
  for (double r : radius) rmax = std::max(rmax, r);
  const double cell = 2.0 * rmax + skin;  // no listed pair spans more than one cell

  // The grid: the periodic box itself, else the particles' bounding rectangle.
  Vec2 lo, extent;
  if (box.is_periodic()) {
    lo = box.lower;
    extent = box.size;
  } else {
    double x0 = x[0], x1 = x[0], y0 = y[0], y1 = y[0];
    for (std::size_t k = 1; k < n; ++k) {
      x0 = std::min(x0, x[k]); x1 = std::max(x1, x[k]);
      y0 = std::min(y0, y[k]); y1 = std::max(y1, y[k]);
    }
    lo = Vec2(x0, y0);
    extent = Vec2(x1 - x0, y1 - y0);
  }
  const bool periodic = box.is_periodic();
  auto cells_along = [&](double len) {
    const double c = std::floor(len / cell);
    return static_cast<int>(std::clamp(c, 1.0, 4096.0));
  };
  const int nx = cells_along(extent.x()), ny = cells_along(extent.y());
  // A periodic axis with fewer than 3 cells would meet the same neighbour
  // cell twice; such small systems are served by brute force.
  if (periodic && (nx < 3 || ny < 3)) {
    out = brute_force_pairs(box, x, y, radius, skin, ghost);
    return;
  }
  const double cx = nx / std::max(extent.x(), std::numeric_limits<double>::min());
  const double cy = ny / std::max(extent.y(), std::numeric_limits<double>::min());

  // Counting sort of the particles by cell.
  std::vector<int> cell_of(n);
  std::vector<int> start(static_cast<std::size_t>(nx * ny) + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const int ix = std::clamp(static_cast<int>((x[k] - lo.x()) * cx), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>((y[k] - lo.y()) * cy), 0, ny - 1);
    cell_of[k] = iy * nx + ix;
    ++start[static_cast<std::size_t>(cell_of[k]) + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<std::uint32_t> members(n);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < n; ++k)
      members[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[k])]++)] = static_cast<std::uint32_t>(k);
  }

  // Each particle against the 3 x 3 block of cells around its own; keep i < j.
  for (std::size_t i = 0; i < n; ++i) {
    const int ci = cell_of[i] % nx, cj = cell_of[i] / nx;
    for (int dy = -1; dy <= 1; ++dy) {
      int yy = cj + dy;
      if (periodic) yy = (yy + ny) % ny;
      else if (yy < 0 || yy >= ny) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        int xx = ci + dx;
        if (periodic) xx = (xx + nx) % nx;
        else if (xx < 0 || xx >= nx) continue;
        const int c = yy * nx + xx;
        for (int m = start[static_cast<std::size_t>(c)]; m < start[static_cast<std::size_t>(c) + 1]; ++m) {
          const std::uint32_t j = members[static_cast<std::size_t>(m)];
          if (j <= i || (!ghost.empty() && ghost[i] && ghost[j])) continue;
          const double r = radius[i] + radius[j] + skin;
          if (separation(box, x[j] - x[i], y[j] - y[i]).squaredNorm() < r * r)
            out.push_back({static_cast<std::uint32_t>(i), j, 0.0, false});
        }
      }
    }
  }
  std::sort(out.begin(), out.end(), key_less);
}

PairList::PairList(double skin) : skin_(skin) {
  require(std::isfinite(skin) && skin >= 0.0, "PairList",
          "skin " + format_number(skin) + " m must be finite and >= 0");
}

bool PairList::needs_rebuild(const Box& box, std::span<const double> x,
                             std::span<const double> y) const {
  if (!tracks(x.size())) return true;
  double worst = 0.0;  // branch-free maximum over the particles
  for (std::size_t k = 0; k < x.size(); ++k) worst = std::max(worst, moved_squared(box, k, x[k], y[k]));
  return moved_beyond_skin(worst);
}

void PairList::permute(std::span<const std::uint32_t> order) {
  const std::vector<std::uint32_t> slot = new_slots(order);
  for (CandidatePair& p : pairs_) {
    require(p.i < slot.size() && p.j < slot.size(), "PairList::permute", "order is shorter than the listed particles");
    const std::uint32_t a = slot[p.i], b = slot[p.j];
    // Swapping i and j reverses the tangent and the relative velocity
    // together, so the spring's scalar value stays as it is.
    p.i = std::min(a, b);
    p.j = std::max(a, b);
  }
  std::sort(pairs_.begin(), pairs_.end(), key_less);
  std::vector<double> scratch;
  permute_slots(x0_, order, scratch);
  permute_slots(y0_, order, scratch);
}

void PairList::restore(std::vector<CandidatePair> pairs, std::vector<double> x0, std::vector<double> y0,
                       std::uint64_t builds) {
  require(x0.size() == y0.size(), "PairList::restore", "the build positions' x and y differ in length");
  for (const CandidatePair& p : pairs)
    require(p.i < p.j && p.j < x0.size(), "PairList::restore", "a pair is not (i < j) of the particles");
  require(std::is_sorted(pairs.begin(), pairs.end(), key_less), "PairList::restore", "the pairs are not sorted");
  pairs_ = std::move(pairs);
  x0_ = std::move(x0);
  y0_ = std::move(y0);
  builds_ = builds;
}

void PairList::save(std::ostream& out) const {
  binary::put(out, skin_);
  binary::put(out, builds_);
  // Field by field: the struct's padding bytes would make the file's bytes
  // depend on memory contents.
  std::vector<std::uint32_t> ij;
  std::vector<double> spring;
  std::vector<std::uint8_t> touching;
  for (const CandidatePair& p : pairs_) {
    ij.push_back(p.i);
    ij.push_back(p.j);
    spring.push_back(p.spring);
    touching.push_back(p.in_contact);
  }
  binary::put(out, ij);
  binary::put(out, spring);
  binary::put(out, touching);
  binary::put(out, x0_);
  binary::put(out, y0_);
}

void PairList::load(std::istream& in, std::size_t particles) {
  double skin = 0.0;
  binary::get(in, skin);
  if (skin != skin_) throw InvalidArgument("checkpoint: written with another skin");
  binary::get(in, builds_);
  std::vector<std::uint32_t> ij;
  std::vector<double> spring;
  std::vector<std::uint8_t> touching;
  binary::get(in, ij, std::uint64_t{1} << 40);
  binary::get(in, spring, std::uint64_t{1} << 40);
  binary::get(in, touching, std::uint64_t{1} << 40);
  if (ij.size() != 2 * spring.size() || touching.size() != spring.size())
    throw InvalidArgument("checkpoint: corrupted pair list");
  pairs_.resize(spring.size());
  for (std::size_t k = 0; k < spring.size(); ++k) pairs_[k] = {ij[2 * k], ij[2 * k + 1], spring[k], touching[k] != 0};
  binary::get(in, x0_, particles);
  binary::get(in, y0_, particles);
  for (const CandidatePair& p : pairs_)
    if (p.i >= p.j || p.j >= particles) throw InvalidArgument("checkpoint: corrupted pair list");
}

void PairList::build(const Box& box, std::span<const double> x, std::span<const double> y,
                     std::span<const double> radius, std::span<const std::uint8_t> ghost) {
  cell_list_pairs(box, x, y, radius, skin_, scratch_, ghost);
  // Carry the springs over: both lists are sorted by (i, j).
  std::size_t o = 0;
  for (CandidatePair& p : scratch_) {
    while (o < pairs_.size() && key_less(pairs_[o], p)) ++o;
    if (o < pairs_.size() && pairs_[o].i == p.i && pairs_[o].j == p.j) {
      p.spring = pairs_[o].spring;
      p.in_contact = pairs_[o].in_contact;
    }
  }
  pairs_.swap(scratch_);
  x0_.assign(x.begin(), x.end());
  y0_.assign(y.begin(), y.end());
  ++builds_;
}

}  // namespace polydem
