#include "polydem/observe/structure.hpp"

#include "polydem/core/error.hpp"

#include <algorithm>
#include <cmath>

namespace polydem {

RadialProfile radial_structure(const System& system, const Clusters& clusters, const RadialBins& bins) {
  require(std::isfinite(bins.r_max) && bins.r_max > 0.0 && bins.bins >= 1 && bins.bins <= 1000000,
          "radial_structure", "r_max must be finite and > 0 m, bins 1 to 1e6");
  const Particles& p = system.particles();
  const std::size_t n = p.size();
  require(clusters.label.size() == n, "radial_structure", "clusters were found for another particle count");
  const Box& box = system.params().box;
  require(box.kind != BoundaryKind::open, "radial_structure", "needs a box (periodic or walls) for the density");
  RadialProfile out;
  out.bins = bins;
  const auto nb = static_cast<std::size_t>(bins.bins);
  out.g.assign(nb, 0.0);
  out.q.assign(nb, 0.0);
  out.pairs.assign(nb, 0);
  // Members of each cluster of two or more.
  std::vector<std::vector<std::uint32_t>> members(clusters.count());
  for (std::uint32_t k = 0; k < n; ++k)
    if (clusters.size[clusters.label[k]] >= 2) members[clusters.label[k]].push_back(k);
  std::vector<double> theta(n);
  for (std::size_t k = 0; k < n; ++k) theta[k] = long_axis_angle(system, k);
  const double inv_w = 1.0 / bins.width();
  for (const auto& m : members)
    for (std::size_t a = 0; a < m.size(); ++a)
      for (std::size_t b = a + 1; b < m.size(); ++b) {
        const std::uint32_t i = m[a], j = m[b];
        Vec2 d(p.x[j] - p.x[i], p.y[j] - p.y[i]);
        if (box.is_periodic()) d = box.minimum_image(d);
        const double r = d.norm();
        if (r >= bins.r_max) continue;
        const auto k = std::min(nb - 1, static_cast<std::size_t>(r * inv_w));
        out.pairs[k] += 2;  // (i, j) and (j, i)
        out.q[k] += 2.0 * std::cos(2.0 * (theta[i] - theta[j]));
      }
  const double rho = static_cast<double>(n) / box.area();
  for (std::size_t k = 0; k < nb; ++k) {
    const double shell = M_PI * (std::pow((k + 1) * bins.width(), 2) - std::pow(k * bins.width(), 2));
    out.g[k] = static_cast<double>(out.pairs[k]) / (static_cast<double>(n) * shell * rho);
    out.q[k] = out.pairs[k] ? out.q[k] / static_cast<double>(out.pairs[k]) : std::nan("");
  }
  return out;
}

NematicParts nematic_parts(const System& system, const std::vector<Contact>& contacts,
                           const std::vector<std::uint8_t>* counted) {
  const Particles& p = system.particles();
  const std::size_t n = p.size();
  require(!counted || counted->size() == n, "nematic_parts", "counted must have one entry per slot");
  // (slot, partner id, q) twice per contact, then each slot's terms in
  // partner-id order.
  struct Term {
    std::uint32_t slot, partner;
    double q;
  };
  std::vector<Term> terms;
  terms.reserve(2 * contacts.size());
  for (const Contact& c : contacts) {
    const bool i_low = p.id[c.i] < p.id[c.j];
    const std::uint32_t lo = i_low ? c.i : c.j, hi = i_low ? c.j : c.i;
    const double q = std::cos(2.0 * (long_axis_angle(system, lo) - long_axis_angle(system, hi)));
    if (!counted || (*counted)[c.i]) terms.push_back({c.i, p.id[c.j], q});
    if (!counted || (*counted)[c.j]) terms.push_back({c.j, p.id[c.i], q});
  }
  std::sort(terms.begin(), terms.end(),
            [](const Term& a, const Term& b) { return a.slot != b.slot ? a.slot < b.slot : a.partner < b.partner; });
  NematicParts out;
  for (std::size_t at = 0; at < terms.size();) {
    std::size_t end = at;
    double sum = 0.0;
    for (; end < terms.size() && terms[end].slot == terms[at].slot; ++end) sum += terms[end].q;
    out.total.add(sum / static_cast<double>(end - at));
    ++out.with;
    at = end;
  }
  return out;
}

double nematic_order_at_contact(const System& system, const std::vector<Contact>& contacts) {
  const NematicParts parts = nematic_parts(system, contacts);
  return parts.with ? parts.total.value() / static_cast<double>(parts.with) : 0.0;
}

ContactSummary summarize_contacts(const System& system, bool clusters, bool nematic) {
  const std::vector<Contact> contacts = find_contacts(system);
  ContactSummary out;
  out.particles = system.particles().size();
  if (clusters) {
    const Clusters c = find_clusters(system.particles().size(), contacts);
    out.multi = c.multi();
    out.largest = c.largest;
    for (std::uint32_t size : c.size) out.in_clusters += size >= 2 ? size : 0;
  }
  if (!nematic) return out;
  const NematicParts parts = nematic_parts(system, contacts);
  out.with_contacts = parts.with;
  out.nematic_order = parts.with ? parts.total.value() / static_cast<double>(parts.with) : 0.0;
  return out;
}

}  // namespace polydem
