// DomainSystem's observables that need more than a sum: the clusters of a
// system spread over ranks, joined across the borders without a gather.
#include "polydem/parallel/domain.hpp"

#include "polydem/parallel/domain_halo.hpp"

#include <algorithm>
#include <numeric>

namespace polydem::parallel {

namespace {

// Union-find over the slots, with path halving.
std::uint32_t root(std::vector<std::uint32_t>& parent, std::uint32_t k) {
  while (parent[k] != k) k = parent[k] = parent[parent[k]];
  return k;
}

}  // namespace

ContactSummary DomainSystem::contact_summary(bool clusters, bool nematic) {
  if (system_.steps() == 0) prepare_forces();  // the start's list and ghosts, as totals do
  const System& s = system_;
  const Particles& p = s.particles();
  const std::size_t n = p.size();
  const std::vector<Contact> contacts = find_contacts(s);
  std::vector<std::uint8_t> owned(n);
  for (std::size_t k = 0; k < n; ++k) owned[k] = !s.is_ghost(k);
  ContactSummary out;
  out.particles = s.total_particles();
  // S: each rank's own particles' parts, every partner in reach (a ghost).
  if (nematic) {
    const NematicParts mine = nematic_parts(s, contacts, &owned);
    const ExactSum total = domain_->sum(mine.total);
    out.with_contacts = domain_->sum(mine.with);
    out.nematic_order = out.with_contacts ? total.value() / static_cast<double>(out.with_contacts) : 0.0;
  }
  if (!clusters) return out;
  // Clusters: this rank's components (its particles and ghosts), each
  // labelled by the lowest label of its members; a ghost's label is its
  // owner's. Repeated until no rank's own particles change label: then
  // every particle carries the lowest id of its whole cluster.
  std::vector<std::uint32_t> parent(n), label(n), lowest(n);
  std::iota(parent.begin(), parent.end(), 0u);
  std::vector<std::uint8_t> touching(n, 0);
  for (const Contact& c : contacts) {
    const std::uint32_t a = root(parent, c.i), b = root(parent, c.j);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
    touching[c.i] = touching[c.j] = 1;
  }
  for (std::size_t k = 0; k < n; ++k) label[k] = p.id[k];
  for (bool again = true; again;) {
    domain_->share(s, label);
    std::fill(lowest.begin(), lowest.end(), UINT32_MAX);
    for (std::uint32_t k = 0; k < n; ++k) {
      std::uint32_t& m = lowest[root(parent, k)];
      m = std::min(m, label[k]);
    }
    std::uint64_t changed = 0;
    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t m = lowest[root(parent, k)];
      if (m != label[k] && owned[k]) ++changed;
      label[k] = m;
    }
    again = domain_->sum(changed) > 0;
  }
  // Sizes: (label, particles here) of this rank's touching particles, added
  // up on rank 0 (a particle without contacts is a cluster of one).
  std::vector<std::uint32_t> labels;
  for (std::size_t k = 0; k < n; ++k)
    if (owned[k] && touching[k]) labels.push_back(label[k]);
  std::sort(labels.begin(), labels.end());
  std::vector<std::byte> pairs;
  for (std::size_t at = 0; at < labels.size();) {
    const std::size_t end = std::upper_bound(labels.begin() + static_cast<std::ptrdiff_t>(at), labels.end(), labels[at]) -
                            labels.begin();
    detail::append(pairs, labels[at]);
    detail::append(pairs, static_cast<std::uint32_t>(end - at));
    at = end;
  }
  const std::vector<std::byte> all = gather_bytes(pairs);
  std::array<unsigned long long, 3> counts{};  // clusters of two or more, in them, largest
  if (domain_->rank() == 0) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> by_label;
    for (std::size_t at = 0; at + 8 <= all.size(); at += 8)
      by_label.emplace_back(detail::read<std::uint32_t>(all.data() + at), detail::read<std::uint32_t>(all.data() + at + 4));
    std::sort(by_label.begin(), by_label.end());
    for (std::size_t at = 0; at < by_label.size();) {
      unsigned long long size = 0;
      std::size_t end = at;
      for (; end < by_label.size() && by_label[end].first == by_label[at].first; ++end) size += by_label[end].second;
      ++counts[0];
      counts[1] += size;
      counts[2] = std::max(counts[2], size);
      at = end;
    }
  }
  MPI_Bcast(counts.data(), 3, MPI_UNSIGNED_LONG_LONG, 0, domain_->comm());
  out.multi = counts[0];
  out.in_clusters = counts[1];
  out.largest = counts[0] ? counts[2] : (out.particles ? 1 : 0);
  return out;
}

}  // namespace polydem::parallel
