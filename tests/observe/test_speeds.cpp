// P(c): normalisation, a delta distribution, and a Gaussian sample against
// the 2D Maxwellian within its counting error.
#include "polydem/observe/speeds.hpp"
#include "polydem/core/error.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>

using namespace polydem;

namespace {
Particles with_velocities(const std::vector<std::pair<double, double>>& v) {
  Particles p;
  for (const auto& [vx, vy] : v) p.push_back(0, 1.0, 1.0, 0, 0, 0, vx, vy, 0);
  return p;
}
}  // namespace

BOOST_AUTO_TEST_SUITE(observe_speeds)

BOOST_AUTO_TEST_CASE(maxwellian_is_normalised_with_unit_mean) {
  double norm = 0.0, mean = 0.0;
  const double h = 1e-4;
  for (double c = 0.5 * h; c < 12.0; c += h) {
    norm += maxwell_2d(c) * h;
    mean += c * maxwell_2d(c) * h;
  }
  BOOST_TEST(norm == 1.0, boost::test_tools::tolerance(1e-8));
  BOOST_TEST(mean == 1.0, boost::test_tools::tolerance(1e-8));
}

BOOST_AUTO_TEST_CASE(equal_speeds_fill_one_bin) {
  const Particles p = with_velocities({{3, 4}, {-5, 0}, {0, 5}, {4, -3}});
  const SpeedDistribution d = speed_distribution(p, 10, 2.0);  // width 0.2: c = 1 in bin 5
  BOOST_TEST(d.mean_speed == 5.0);
  for (std::size_t k = 0; k < 10; ++k) BOOST_TEST(d.density[k] == (k == 5 ? 1.0 / 0.2 : 0.0), boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(gaussian_velocities_give_the_maxwellian) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 0.7);
  std::vector<std::pair<double, double>> v(200000);
  for (auto& x : v) x = {g(rng), g(rng)};
  const SpeedDistribution d = speed_distribution(with_velocities(v), 40, 4.0);
  double total = static_cast<double>(d.beyond) / v.size();
  for (std::size_t k = 0; k < d.density.size(); ++k) {
    total += d.density[k] * d.width();
    // Expected count in the bin from the Maxwellian (midpoint rule is enough
    // at this width against a 5-sigma counting band).
    const double expected = maxwell_2d(d.centre(k)) * d.width() * v.size();
    const double counted = d.density[k] * d.width() * v.size();
    BOOST_TEST(std::abs(counted - expected) < 5.0 * std::sqrt(expected) + 0.01 * expected);
  }
  BOOST_TEST(total == 1.0, boost::test_tools::tolerance(1e-12));
  BOOST_CHECK_THROW(speed_distribution(with_velocities(v), 0), InvalidArgument);
  BOOST_CHECK_THROW(speed_distribution(Particles{}), InvalidArgument);
}

BOOST_AUTO_TEST_SUITE_END()
