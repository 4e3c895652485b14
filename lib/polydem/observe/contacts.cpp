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
    Vec2 d(p.x[c.j] - p.x[c.i], p.y[c.j] - p.y[c.i]);
    if (box.is_periodic()) d = box.minimum_image(d);
    const Pose pi(p.x[c.i], p.y[c.i], p.angle[c.i]);
    const Pose pj(p.x[c.i] + d.x(), p.y[c.i] + d.y(), p.angle[c.j]);
    const ContactGeometry g =
        collide(system.shape(p.shape[c.i]), pi, system.shape(p.shape[c.j]), pj, system.params().tolerances, true);
    if (g.touching && g.area > min_area) out.push_back({c.i, c.j, g.area, d});
  }
  return out;
}

double long_axis_angle(const System& system, std::size_t slot) {
  const Particles& p = system.particles();
  return p.angle[slot] + system.shape(p.shape[slot]).principal_axis_angle();
}

}  // namespace polydem
