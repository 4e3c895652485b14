// polydem::fit_decay and fit_power_law: exact curves are recovered, noise
// gives honest error bars, degenerate input is refused without NaN results.
#include "polydem/analysis/decay_fit.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <random>

using namespace polydem;

namespace {
Series haff_like(double e0, double tau, double beta, double noise, unsigned seed) {
  Series s;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k <= 80; ++k) {
    const double t = 0.01 * std::pow(10.0, k / 20.0);  // 0.01 .. 1e2 s, log-spaced
    s.t.push_back(t);
    s.y.push_back(e0 / std::pow(1.0 + t / tau, beta) * std::exp(noise * n(rng)));
  }
  return s;
}
}  // namespace

BOOST_AUTO_TEST_CASE(exact_curve_is_recovered) {
  const Series s = haff_like(2.5, 3.0, 5.0 / 3.0, 0.0, 1);
  const DecayFit f = fit_decay(s, 1.0, 2.0);  // guesses off by 3x and 20%
  BOOST_REQUIRE(f.ok);
  BOOST_TEST(f.beta == 5.0 / 3.0, boost::test_tools::tolerance(1e-8));
  BOOST_TEST(f.tau == 3.0, boost::test_tools::tolerance(1e-8));
  BOOST_TEST(f.e0 == 2.5, boost::test_tools::tolerance(1e-8));
}

BOOST_AUTO_TEST_CASE(noisy_curve_errors_cover_the_truth) {
  // 1% log-normal noise: over 20 seeds the fitted beta lies within 3 of its
  // own standard errors of the truth every time, and the errors are not tiny.
  int inside = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const DecayFit f = fit_decay(haff_like(1.0, 2.0, 2.0, 0.01, seed), 2.0, 2.0);
    BOOST_REQUIRE(f.ok);
    BOOST_TEST(f.beta_err > 1e-4);
    inside += std::abs(f.beta - 2.0) <= 3.0 * f.beta_err;
  }
  BOOST_TEST(inside >= 19);
}

BOOST_AUTO_TEST_CASE(fit_window_and_nonpositive_points) {
  Series s = haff_like(1.0, 2.0, 2.0, 0.0, 1);
  s.y[3] = 0.0;   // left out, not log(0)
  s.y[5] = -1.0;
  const DecayFit f = fit_decay(s, 2.0, 2.0, 0.1);
  BOOST_REQUIRE(f.ok);
  BOOST_TEST(f.beta == 2.0, boost::test_tools::tolerance(1e-8));
  Series few;
  few.t = {1, 2, 3};
  few.y = {1, 0.5, 0.3};
  BOOST_TEST(!fit_decay(few, 1.0, 2.0).ok);
}

BOOST_AUTO_TEST_CASE(power_law_slope_and_error) {
  Series s;
  for (int k = 1; k <= 30; ++k) {
    s.t.push_back(k);
    s.y.push_back(7.0 * std::pow(k, -1.2));
  }
  const PowerLaw p = fit_power_law(s, 5.0, 30.0);
  BOOST_TEST(p.points == 26u);
  BOOST_TEST(p.exponent == -1.2, boost::test_tools::tolerance(1e-10));
  BOOST_TEST(p.error < 1e-10);
  BOOST_TEST(std::isnan(fit_power_law(s, 100.0, 200.0).exponent));
}
