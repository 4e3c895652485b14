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

#include "polydem/core/exact_sum.hpp"
#include "polydem/observe/clusters.hpp"

#include <cstdint>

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

/// S of the current configuration from its contacts: nematic_parts() over
/// every particle, total / with (0 without contacts).
double nematic_order_at_contact(const System& system, const std::vector<Contact>& contacts);

/// The sums S is made of. Each particle's mean of cos 2(theta_lo - theta_hi)
/// over its contacts (lo, hi: the pair's lower and higher id) is added in
/// the order of its partners' ids, and the particles' means exactly
/// (ExactSum): the same bits whatever the slots' order, and over MPI ranks
/// the parts of every rank's own particles add up to one process's.
struct NematicParts {
  ExactSum total;          ///< the sum of the counted particles' means
  std::uint64_t with = 0;  ///< counted particles with at least one contact
};
/// Over the slots with counted[k] != 0 (null: every slot).
NematicParts nematic_parts(const System& system, const std::vector<Contact>& contacts,
                           const std::vector<std::uint8_t>* counted = nullptr);

/// What the samples record of the contacts: the clusters' counts (paper
/// section 3) and S, the same on one process and over MPI ranks
/// (DomainSystem::contact_summary()).
struct ContactSummary {
  std::uint64_t particles = 0;          ///< in the whole system
  std::uint64_t multi = 0;              ///< clusters of two or more
  std::uint64_t largest = 0;            ///< the largest cluster (1 when nothing touches; 0 when empty)
  std::uint64_t in_clusters = 0;        ///< particles in clusters of two or more
  std::uint64_t with_contacts = 0;      ///< particles with at least one contact (= in_clusters)
  double nematic_order = 0.0;           ///< S (nematic_order_at_contact)
};
/// The summary of a System on one process; what is not asked for (the
/// clusters' counts, S and with_contacts) is left at zero and not computed.
ContactSummary summarize_contacts(const System& system, bool clusters = true, bool nematic = true);

}  // namespace polydem
