#include "polydem/observe/contacts.hpp"

#include "polydem/core/error.hpp"
#include "polydem/neighbor/pair_list.hpp"

#include <cmath>
#include <vector>

namespace polydem {

std::vector<Contact> find_contacts(const System& system, double min_area) {
  require(std::isfinite(min_area) && min_area > 0.0, "find_contacts",
          "min_area = " + format_number(min_area) + " m^2 must be finite and > 0");
  const Particles& p = system.particles();
  const Box& box = system.params().box;
  std::vector<double> radius(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) radius[k] = system.shape(p.shape[k]).bounding_radius();
  std::vector<CandidatePair> pairs;
  cell_list_pairs(box, p.x, p.y, radius, 0.0, pairs);
  std::vector<Contact> out;
  for (const CandidatePair& c : pairs) {
    // The geometry from the lower id to the higher, so that a pair gives the
    // same bits whatever slots its particles hold (over MPI ranks too).
    const bool flip = p.id[c.j] < p.id[c.i];
    const std::uint32_t a = flip ? c.j : c.i, b = flip ? c.i : c.j;
    Vec2 d(p.x[b] - p.x[a], p.y[b] - p.y[a]);
    if (box.is_periodic()) d = box.minimum_image(d);
    const Pose pa(p.x[a], p.y[a], p.angle[a]);
    const Pose pb(p.x[a] + d.x(), p.y[a] + d.y(), p.angle[b]);
    const ContactGeometry g =
        collide(system.shape(p.shape[a]), pa, system.shape(p.shape[b]), pb, system.params().tolerances, true);
    if (g.touching && g.area > min_area) out.push_back({c.i, c.j, g.area, flip ? Vec2(-d) : d});
  }
  return out;
}

double long_axis_angle(const System& system, std::size_t slot) {
  const Particles& p = system.particles();
  return p.angle[slot] + system.shape(p.shape[slot]).principal_axis_angle();
}

}  // namespace polydem
