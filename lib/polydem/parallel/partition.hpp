// Partition: which process owns which part of the plane, cut by Zoltan's
// recursive coordinate bisection (Sandia's Zoltan, Debian's
// libtrilinos-zoltan-dev). Each process offers the points of the particles
// it owns, with weights; cut() is collective, and afterwards every process
// answers owner() and near() alike from the same cuts.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <span>
#include <vector>

struct Zoltan_Struct;

namespace polydem::parallel {

/// Regions of the plane, one per process of a communicator (above).
class Partition {
 public:
  /// No cuts yet, for the processes of `comm` (collective).
  explicit Partition(MPI_Comm comm);
  ~Partition();
  Partition(const Partition&) = delete;
  Partition& operator=(const Partition&) = delete;

  /// New cuts for the points this process owns (x, y [m], their ids, and
  /// each one's weight: its estimated work; empty for equal weights), and
  /// each process's share of the total weight (`part_sizes`, one per
  /// process, the same on all; empty for equal shares: a faster process
  /// takes more). Collective.
  void cut(std::span<const double> x, std::span<const double> y, std::span<const std::uint32_t> ids,
           std::span<const float> weight, std::span<const float> part_sizes = {});
  /// The process whose region holds (x, y) [m].
  int owner(double x, double y) const;
  /// The processes whose regions meet the rectangle [x0, x1] x [y0, y1] [m],
  /// appended to `out` (not cleared).
  void near(double x0, double y0, double x1, double y1, std::vector<int>& out) const;
  /// Whether the rectangle [x0, x1] x [y0, y1] [m] lies inside this
  /// process's own region, away from its edges (then owner() of any point
  /// in it is this process, and near() is this process alone).
  bool inside_mine(double x0, double y0, double x1, double y1) const {
    return x0 > box_[0] && y0 > box_[1] && x1 < box_[2] && y1 < box_[3];
  }
  /// Cuts made so far.
  std::uint64_t cuts() const { return cuts_; }

 private:
  Zoltan_Struct* zz_ = nullptr;
  int ranks_ = 1, rank_ = 0;
  std::uint64_t cuts_ = 0;
  double box_[4] = {0.0, 0.0, -1.0, -1.0};  // this process's region: x0, y0, x1, y1 [m] (empty before a cut)
  mutable std::vector<int> scratch_;
  // What the callbacks read during cut().
  std::span<const double> x_, y_;
  std::span<const std::uint32_t> ids_;
  std::span<const float> weight_;
  friend struct PartitionCallbacks;
};

}  // namespace polydem::parallel
