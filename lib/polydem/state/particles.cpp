#include "polydem/state/particles.hpp"

#include "polydem/core/error.hpp"

namespace polydem {

namespace {

template <class T>
void apply(std::vector<T>& v, std::span<const std::uint32_t> order, std::vector<T>& scratch) {
  scratch.resize(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
  v.swap(scratch);
}

}  // namespace

void Particles::permute(std::span<const std::uint32_t> order) {
  require(order.size() == size(), "Particles::permute",
          "order has " + std::to_string(order.size()) + " entries for " + std::to_string(size()) + " particles");
  std::vector<double> d;
  for (auto* v : {&x, &y, &angle, &vx, &vy, &omega, &fx, &fy, &torque, &mass, &inertia, &inv_mass, &inv_inertia})
    apply(*v, order, d);
  std::vector<std::uint32_t> u;
  apply(shape, order, u);
  apply(id, order, u);
  std::vector<std::int32_t> s;
  apply(image_x, order, s);
  apply(image_y, order, s);
}

}  // namespace polydem
