// Particles::permute moves every per-particle value with its particle.
#include "polydem/core/error.hpp"
#include "polydem/state/particles.hpp"

#include <boost/test/unit_test.hpp>

#include <vector>

using namespace polydem;

BOOST_AUTO_TEST_SUITE(state_particles)

BOOST_AUTO_TEST_CASE(ids_label_particles_in_order_of_addition) {
  Particles p;
  for (int k = 0; k < 4; ++k) p.push_back(0, 1.0, 1.0, k, 0, 0, 0, 0, 0);
  for (std::uint32_t k = 0; k < 4; ++k) BOOST_TEST(p.id[k] == k);
}

BOOST_AUTO_TEST_CASE(permute_moves_every_field) {
  Particles p;
  // Particle k carries the value k + (field number) / 100 in every field.
  for (int k = 0; k < 5; ++k) {
    p.push_back(static_cast<std::uint32_t>(k), 1.0 + k, 2.0 + k, k + 0.01, k + 0.02, k + 0.03, k + 0.04, k + 0.05,
                k + 0.06);
    p.fx[static_cast<std::size_t>(k)] = k + 0.07;
    p.fy[static_cast<std::size_t>(k)] = k + 0.08;
    p.torque[static_cast<std::size_t>(k)] = k + 0.09;
    p.image_x[static_cast<std::size_t>(k)] = k;
    p.image_y[static_cast<std::size_t>(k)] = -k;
  }
  const std::vector<std::uint32_t> order{3, 0, 4, 1, 2};
  p.permute(order);
  for (std::size_t s = 0; s < order.size(); ++s) {
    const double k = order[s];
    BOOST_TEST(p.id[s] == order[s]);
    BOOST_TEST(p.shape[s] == order[s]);
    BOOST_TEST(p.x[s] == k + 0.01);
    BOOST_TEST(p.y[s] == k + 0.02);
    BOOST_TEST(p.angle[s] == k + 0.03);
    BOOST_TEST(p.vx[s] == k + 0.04);
    BOOST_TEST(p.vy[s] == k + 0.05);
    BOOST_TEST(p.omega[s] == k + 0.06);
    BOOST_TEST(p.fx[s] == k + 0.07);
    BOOST_TEST(p.fy[s] == k + 0.08);
    BOOST_TEST(p.torque[s] == k + 0.09);
    BOOST_TEST(p.mass[s] == 1.0 + k);
    BOOST_TEST(p.inertia[s] == 2.0 + k);
    BOOST_TEST(p.inv_mass[s] == 1.0 / (1.0 + k));
    BOOST_TEST(p.inv_inertia[s] == 1.0 / (2.0 + k));
    BOOST_TEST(p.image_x[s] == static_cast<int>(order[s]));
    BOOST_TEST(p.image_y[s] == -static_cast<int>(order[s]));
  }
  const std::vector<std::uint32_t> short_order{0, 1};
  BOOST_CHECK_THROW(p.permute(short_order), InvalidArgument);
}

BOOST_AUTO_TEST_SUITE_END()
