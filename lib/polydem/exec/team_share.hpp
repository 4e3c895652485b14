// TeamShare: how a team of threads splits a loop into contiguous ranges, in
// thread order, in proportion to weights that follow each thread's measured
// speed. On a shared host the two vCPUs of a machine may run at different
// speeds (another tenant on one of them); equal shares then leave the fast
// thread waiting at every barrier for the slow one.
//
// Results never depend on the split: every loop that uses a share updates
// each item on its own, and every sum over items runs in a fixed order.
#pragma once

#include <cstddef>
#include <span>
#include <utility>
#include <vector>

namespace polydem {

/// Each thread's share of a loop's items, following the threads' speeds (above).
class TeamShare {
 public:
  /// Equal shares for a team of `team` threads (>= 1).
  explicit TeamShare(std::size_t team = 1) { reset(team); }
  /// Equal shares again, for a team of `team` threads (>= 1).
  void reset(std::size_t team);
  /// The team's size.
  std::size_t team() const { return cut_.size() - 1; }

  /// Thread t's items [first, second) of a loop over `count` items. A team
  /// of another size than this share's gets equal shares.
  std::pair<std::size_t, std::size_t> range(std::size_t t, std::size_t team, std::size_t count) const;

  /// New shares from the time each thread spent on its current share [s]
  /// (any unit, the same for all): each thread's speed is its share over its
  /// time, and the new shares go halfway from the old ones towards shares in
  /// proportion to the speeds (noise in one measurement moves them little).
  /// No share falls below a quarter of an equal one. Ignored when a time is
  /// not positive or the sizes differ.
  void rebalance(std::span<const double> busy);

  /// The current fractions of the work, in thread order (they sum to 1).
  std::vector<double> shares() const;

 private:
  std::vector<double> cut_;  // cut_[t]: fraction of the items before thread t; cut_[team] = 1
};

}  // namespace polydem
