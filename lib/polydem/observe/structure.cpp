#include "polydem/observe/structure.hpp"

#include "polydem/core/error.hpp"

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

double nematic_order_at_contact(const System& system, const std::vector<Contact>& contacts) {
  const std::size_t n = system.particles().size();
  std::vector<double> sum(n, 0.0);
  std::vector<int> count(n, 0);
  for (const Contact& c : contacts) {
    const double q = std::cos(2.0 * (long_axis_angle(system, c.i) - long_axis_angle(system, c.j)));
    sum[c.i] += q;
    sum[c.j] += q;
    ++count[c.i];
    ++count[c.j];
  }
  double s = 0.0;
  std::size_t with = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (count[k] > 0) {
      s += sum[k] / count[k];
      ++with;
    }
  return with ? s / static_cast<double>(with) : 0.0;
}

}  // namespace polydem
