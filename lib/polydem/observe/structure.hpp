// Structure of the clusters (paper section 3, eqs. 7-9).
//
//  G(r)  radial distribution of connected particles: for every ordered pair
//        (i, j) in the same cluster, j at distance r from i (nearest image),
//        G(r) = N(r, r + dr) / (N 2 pi r dr rho), rho = N / A, averaged over
//        all N particles as references (eq. 7; "a mean value obtained over
//        the whole system"). Far from any cluster structure G -> 0, not 1:
//        only connected particles count.
//  Q(r)  orientational correlation of connected particles: the mean of
//        cos 2(theta_i - theta_j) over those pairs at distance r (eq. 8);
//        theta is the long axis (contacts.hpp). 1 aligned, -1 perpendicular.
//  S     local nematic order at contact: the mean over particles with at
//        least one contact of the mean of cos 2(theta_i - theta_j) over their
//        contacts (eq. 9; the paper's 1/N sum is read over particles that
//        have contacts, as 1/N_c is undefined for the others). 0 when there
//        are no contacts.
// Distances are nearest images in a periodic box: exact for clusters
// smaller than half the box; a cluster that spans the box is measured
// pair by pair through the nearest image.
#pragma once

#include "polydem/observe/clusters.hpp"

#include <vector>

namespace polydem {

/// The bins of G(r) and Q(r): [0, r_max) in equal widths.
struct RadialBins {
  double r_max = 10.0;  ///< [m]
  int bins = 100;       ///< bins
  /// A bin's width [m].
  double width() const { return r_max / bins; }
  /// The centre of bin k [m].
  double centre(int k) const { return (k + 0.5) * width(); }
};

/// G(r) and Q(r) (paper eqs. 7-8) over the bins.
struct RadialProfile {
  RadialBins bins;                   ///< the bins used
  std::vector<double> g;             ///< G(r) per bin
  std::vector<double> q;             ///< Q(r) per bin (NaN where no pair fell)
  std::vector<std::size_t> pairs;    ///< ordered pairs per bin
};

/// G(r) and Q(r) of the current configuration.
RadialProfile radial_structure(const System& system, const Clusters& clusters, const RadialBins& bins);

/// S of the current configuration from its contacts.
double nematic_order_at_contact(const System& system, const std::vector<Contact>& contacts);

}  // namespace polydem
