#include "polydem/observe/clusters.hpp"

#include "polydem/core/error.hpp"

#include <algorithm>
#include <numeric>

namespace polydem {

std::size_t Clusters::multi() const {
  return static_cast<std::size_t>(std::count_if(size.begin(), size.end(), [](std::uint32_t s) { return s >= 2; }));
}

std::vector<std::size_t> Clusters::size_histogram() const {
  std::vector<std::size_t> h(largest + 1, 0);
  for (std::uint32_t s : size) ++h[s];
  return h;
}

Clusters find_clusters(std::size_t n, const std::vector<Contact>& contacts) {
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto root = [&](std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];  // path halving
    return a;
  };
  for (const Contact& c : contacts) {
    require(c.i < n && c.j < n, "find_clusters", "contact refers to a particle beyond n = " + std::to_string(n));
    const std::uint32_t a = root(c.i), b = root(c.j);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // the lower slot is the root: a stable numbering
  }
  Clusters out;
  out.label.assign(n, 0);
  std::vector<std::uint32_t> id_of_root(n, UINT32_MAX);
  for (std::uint32_t k = 0; k < n; ++k) {
    const std::uint32_t r = root(k);
    if (id_of_root[r] == UINT32_MAX) {
      id_of_root[r] = static_cast<std::uint32_t>(out.size.size());
      out.size.push_back(0);
    }
    out.label[k] = id_of_root[r];
    ++out.size[id_of_root[r]];
  }
  for (std::uint32_t s : out.size) out.largest = std::max<std::size_t>(out.largest, s);
  return out;
}

}  // namespace polydem
