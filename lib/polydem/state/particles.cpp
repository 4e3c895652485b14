#include "polydem/state/particles.hpp"

#include "polydem/core/error.hpp"
#include "polydem/core/permute.hpp"

namespace polydem {

void Particles::permute(std::span<const std::uint32_t> order) {
  require(order.size() == size(), "Particles::permute",
          "order has " + std::to_string(order.size()) + " entries for " + std::to_string(size()) + " particles");
  std::vector<double> d;
  for (auto* v : {&x, &y, &angle, &vx, &vy, &omega, &fx, &fy, &torque, &mass, &inertia, &inv_mass, &inv_inertia})
    permute_slots(*v, order, d);
  std::vector<std::uint32_t> u;
  permute_slots(shape, order, u);
  permute_slots(id, order, u);
  std::vector<std::int32_t> s;
  permute_slots(image_x, order, s);
  permute_slots(image_y, order, s);
}

}  // namespace polydem
