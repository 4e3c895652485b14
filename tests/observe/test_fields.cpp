// Coarse-grained fields: mass and area are conserved by the binning, and a
// uniform flow is seen unchanged in every occupied cell.
#include "polydem/core/error.hpp"
#include "polydem/geometry/shapes.hpp"
#include "polydem/observe/fields.hpp"
#include "polydem/simulation/initial_state.hpp"

#include <boost/test/unit_test.hpp>

using namespace polydem;

BOOST_AUTO_TEST_SUITE(observe_fields)

BOOST_AUTO_TEST_CASE(uniform_flow_and_area_conservation) {
  SystemParams sp;
  sp.box = Box::periodic(60.0, 30.0, Vec2(-10.0, 5.0));
  System s(sp);
  const auto r = s.add_shape(paper_rectangle(3.0), 2.0), d = s.add_shape(Disc(0.8), 1.0);
  std::vector<std::uint32_t> shapes;
  for (int k = 0; k < 120; ++k) shapes.push_back(k % 2 ? r : d);
  GasParams gp;
  gp.seed = 4;
  add_random_gas(s, shapes, gp);
  for (std::size_t k = 0; k < s.particles().size(); ++k) s.set_velocity(k, Vec2(1.0, -2.0), 0.3);
  const CoarseField f = coarse_grain(s, 6, 3);
  double area = 0.0;
  int count = 0;
  for (int iy = 0; iy < 3; ++iy)
    for (int ix = 0; ix < 6; ++ix) {
      const std::size_t c = f.index(ix, iy);
      area += f.area_fraction[c] * f.cell.x() * f.cell.y();
      count += f.count[c];
      if (f.count[c] > 0) {
        BOOST_TEST(f.velocity[c].x() == 1.0, boost::test_tools::tolerance(1e-12));
        BOOST_TEST(f.velocity[c].y() == -2.0, boost::test_tools::tolerance(1e-12));
      }
    }
  BOOST_TEST(count == 120);
  BOOST_TEST(area == 60.0 * (3.0 + M_PI * 0.64), boost::test_tools::tolerance(1e-12));
  BOOST_TEST(f.centre(0, 0).x() == -5.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(f.centre(0, 0).y() == 10.0, boost::test_tools::tolerance(1e-12));
  BOOST_CHECK_THROW(coarse_grain(s, 0, 3), InvalidArgument);
}

BOOST_AUTO_TEST_CASE(a_particle_lands_in_its_cell) {
  SystemParams sp;
  sp.box = Box::walls(10.0, 10.0);
  System s(sp);
  const auto d = s.add_shape(Disc(0.5), 1.0);
  s.add_particle(d, Pose(7.5, 2.5, 0.0), Vec2(0.5, 0.25));
  const CoarseField f = coarse_grain(s, 4, 4);  // cells of 2.5 m: (3, 1)
  BOOST_TEST(f.count[f.index(3, 1)] == 1);
  BOOST_TEST(f.area_fraction[f.index(3, 1)] == M_PI * 0.25 / 6.25, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(f.velocity[f.index(3, 1)].x() == 0.5);
}

BOOST_AUTO_TEST_SUITE_END()
