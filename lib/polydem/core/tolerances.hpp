// Every geometric tolerance polydem uses, in one place, with its meaning and
// default. Lengths are relative to a scale of the pair (the larger bounding
// radius), so that the same numbers work for particles of any size.
#pragma once

namespace polydem {

/// The narrow phase's tolerances (defaults suit any particle size).
struct GeometryTolerances {
  /// A vertex whose signed distance to a clipping line is within
  /// line_snap * scale is taken to lie exactly on it. This makes exact ties
  /// (a vertex on an edge, collinear edges) behave the same for (i,j) and
  /// (j,i). The default, 2^-50 ~ 8.9e-16, is a few units of round-off of
  /// coordinates of size `scale`: it never swallows a real overlap wider than
  /// that, and moves a computed area by at most line_snap * scale * perimeter.
  double line_snap = 8.8817841970012523e-16;

  /// Below |chord| < chord_min * scale the chord does not define a normal
  /// (one polygon inside the other, identical poses, a symmetric "+" overlap):
  /// the normal falls back to the centre-to-centre line, then to the first
  /// body's x axis. Dimensionless.
  double chord_min = 1e-12;

  /// Edges shorter than edge_min * scale are dropped when crossing points are
  /// found, so that round-off duplicates do not count as extra crossings.
  double edge_min = 1e-13;
};

/// Paper section 3: two particles belong to the same cluster when their
/// overlap area exceeds this [m^2].
inline constexpr double kPaperClusterAreaThreshold = 1e-6;

}  // namespace polydem
