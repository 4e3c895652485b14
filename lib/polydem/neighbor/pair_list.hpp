// PairList: the candidate pairs of the force pass (a Verlet list) and the
// contact history that rides on them.
//
// A pair (i, j), i < j, is listed when the centres are closer than
// r_i + r_j + skin (bounding radii; minimum image in a periodic box). The list
// stays valid until some particle has moved skin/2 since the last build
// (rotation never matters: bounding circles are centred on the centroid), so
// it is rebuilt only then. Pairs are sorted by (i, j): the force pass visits
// them in a fixed order (reproducible sums), and the tangential springs of
// the old list are carried to the new one by merging on that key. The key
// holds no image shift, so a spring survives a particle's wrap through a
// periodic boundary (only one image can touch: see Box).
#pragma once

#include "polydem/state/box.hpp"

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <span>
#include <vector>

namespace polydem {

/// A listed pair of particles (slots i < j) and its contact history.
struct CandidatePair {
  std::uint32_t i = 0;         ///< the lower slot
  std::uint32_t j = 0;         ///< the higher slot (i < j)
  double spring = 0.0;         ///< tangential spring xi [m] (0: no contact history)
  bool in_contact = false;     ///< touched at the last force pass
  /// The force pass's certificate that the pair is apart [m]: it cannot
  /// touch while the two particles' move bounds (System: how far any point
  /// of a particle can have moved since the list was built) add up to less
  /// than this. Set when a pass finds the pair apart; not saved (a loaded
  /// or rebuilt list starts without certificates).
  double apart = -std::numeric_limits<double>::infinity();
};

/// Verlet list: the pairs whose bounding circles come within the skin, built
/// by a cell list and rebuilt once a particle may have moved skin/2.
class PairList {
 public:
  /// skin [m] >= 0; 0 rebuilds at every step.
  explicit PairList(double skin = 0.0);

  /// Whether some particle moved more than skin/2 since the last build.
  bool needs_rebuild(const Box& box, std::span<const double> x, std::span<const double> y) const;
  /// The same test in two parts, for callers that find the largest move
  /// themselves: whether the list has been built for n particles with a
  /// skin (else it must be built), and whether a squared move [m^2] from
  /// the build positions (moved_squared) exceeds (skin/2)^2.
  bool tracks(std::size_t n) const { return builds_ > 0 && n == x0_.size() && skin_ > 0.0; }
  /// Whether a squared move moved_sq [m^2] exceeds (skin/2)^2.
  bool moved_beyond_skin(double moved_sq) const { return moved_sq > 0.25 * skin_ * skin_; }

  /// Rebuilds with a cell list (brute force for tiny systems), keeping the
  /// springs of pairs that stay listed and were in contact. With `ghost`
  /// (one flag per particle), pairs of two ghosts are left out: no process
  /// needs them (System::attach_halo()).
  void build(const Box& box, std::span<const double> x, std::span<const double> y,
             std::span<const double> radius, std::span<const std::uint8_t> ghost = {});

  /// Follows Particles::permute: new slot k holds old slot order[k]. The
  /// list stays valid (same pairs, relabelled and re-sorted, springs kept).
  void permute(std::span<const std::uint32_t> order);

  /// Puts a list in place as it was built elsewhere: its pairs (sorted by
  /// (i, j), i < j), the build positions per particle [m] and the count of
  /// builds (a system spread over processes takes its part of the list).
  void restore(std::vector<CandidatePair> pairs, std::vector<double> x0, std::vector<double> y0, std::uint64_t builds);

  /// Checkpoints: the list, its springs and the build positions.
  void save(std::ostream& out) const;
  /// Reads what save() wrote, for `particles` particles.
  void load(std::istream& in, std::size_t particles);

  /// How far [m] particle k at (x, y) has moved since the last build (nearest image).
  Vec2 moved(const Box& box, std::size_t k, double x, double y) const {
    double dx = x - x0_[k], dy = y - y0_[k];
    if (box.is_periodic()) {
      dx = box.near_image_x(dx);
      dy = box.near_image_y(dy);
    }
    return Vec2(dx, dy);
  }
  /// Squared distance [m^2] particle k at (x, y) has moved since the last build.
  double moved_squared(const Box& box, std::size_t k, double x, double y) const {
    return moved(box, k, x, y).squaredNorm();
  }

  /// The listed pairs, sorted by (i, j).
  std::vector<CandidatePair>& pairs() { return pairs_; }
  /// The listed pairs, sorted by (i, j).
  const std::vector<CandidatePair>& pairs() const { return pairs_; }
  /// [m]
  double skin() const { return skin_; }
  /// The x positions [m] at the last build (empty before the first).
  std::span<const double> build_x() const { return x0_; }
  /// The y positions [m] at the last build.
  std::span<const double> build_y() const { return y0_; }
  /// Builds so far.
  std::uint64_t builds() const { return builds_; }

 private:
  double skin_;
  std::vector<CandidatePair> pairs_, scratch_;
  std::vector<double> x0_, y0_;  // positions at the last build
  std::uint64_t builds_ = 0;
};

/// All pairs i < j whose centres are closer than r_i + r_j + skin, by brute
/// force, sorted: the reference the cell list is tested against.
std::vector<CandidatePair> brute_force_pairs(const Box& box, std::span<const double> x,
                                             std::span<const double> y,
                                             std::span<const double> radius, double skin,
                                             std::span<const std::uint8_t> ghost = {});

/// The same with a cell list: O(N) for a homogeneous gas. With `ghost`,
/// both leave out the pairs of two flagged particles.
void cell_list_pairs(const Box& box, std::span<const double> x, std::span<const double> y,
                     std::span<const double> radius, double skin,
                     std::vector<CandidatePair>& out, std::span<const std::uint8_t> ghost = {});

}  // namespace polydem
