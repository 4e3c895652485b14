// Force laws: signs, clamps, finite-difference checks against an energy
// where the law has one, and the Cundall-Strack spring's stick, slip and
// reset rule.
#include "polydem/contact/normal_laws.hpp"
#include "polydem/contact/tangential_laws.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>

using namespace polydem;

namespace {
ContactGeometry geom(double depth, double area) {
  ContactGeometry g;
  g.touching = true;
  g.depth = depth;
  g.area = area;
  return g;
}
}  // namespace

BOOST_AUTO_TEST_SUITE(contact_laws)

BOOST_AUTO_TEST_CASE(area_law_signs_and_clamp) {
  AreaLaw::Params p;
  p.k_n = 400.0;
  p.gamma_n = 1e3;
  const auto g = geom(0.01, 0.05);
  // At rest: purely elastic and repulsive.
  BOOST_TEST(AreaLaw::force(p, g, 2.0, 0.0) == 400.0 * 0.05);
  // Approaching (v_n < 0): damping adds repulsion; separating: subtracts.
  BOOST_TEST(AreaLaw::force(p, g, 2.0, -0.1) > 20.0);
  BOOST_TEST(AreaLaw::force(p, g, 2.0, 0.1) < 20.0);
  BOOST_TEST(AreaLaw::force(p, g, 2.0, 0.1) == 20.0 - 2.0 * 1e3 * 0.1);  // may turn attractive
  p.clamp_repulsive = true;
  BOOST_TEST(AreaLaw::force(p, g, 2.0, 0.1) == 0.0);
}

BOOST_AUTO_TEST_CASE(depth_laws_are_minus_the_gradient_of_their_energy) {
  // Linear: U = k d^2 / 2; Hertz: U = (2/5) rho d^(5/2). Undamped F = dU/dd.
  LinearDepthLaw::Params lp;
  lp.k_n = 3e3;
  HertzLaw::Params hp;
  hp.rho = 2e4;
  for (double d : {1e-4, 3e-3, 2e-2}) {
    const double h = 1e-7 * d;
    auto ul = [&](double x) { return 0.5 * lp.k_n * x * x; };
    auto uh = [&](double x) { return 0.4 * hp.rho * std::pow(x, 2.5); };
    const double fl = LinearDepthLaw::force(lp, geom(d, 0), 1.0, 0.0);
    const double fh = HertzLaw::force(hp, geom(d, 0), 1.0, 0.0);
    BOOST_TEST(std::abs(fl - (ul(d + h) - ul(d - h)) / (2 * h)) < 1e-6 * fl);
    BOOST_TEST(std::abs(fh - (uh(d + h) - uh(d - h)) / (2 * h)) < 1e-6 * fh);
  }
}

BOOST_AUTO_TEST_CASE(hertz_damping_is_proportional_to_sqrt_depth_and_rate) {
  HertzLaw::Params hp;
  hp.rho = 1e4;
  hp.dissipation = 1e-3;
  hp.clamp_repulsive = false;
  const double d = 4e-3, vn = -0.5;  // approaching: d(delta)/dt = 0.5
  const double f = HertzLaw::force(hp, geom(d, 0), 1.0, vn);
  BOOST_TEST(std::abs(f - hp.rho * (std::pow(d, 1.5) + 1.5 * 1e-3 * std::sqrt(d) * 0.5)) < 1e-12 * f);
  hp.clamp_repulsive = true;
  BOOST_TEST(HertzLaw::force(hp, geom(d, 0), 1.0, 50.0) == 0.0);
}

BOOST_AUTO_TEST_CASE(cundall_strack_sticks_below_the_cap) {
  CundallStrack::Params p;
  p.k_t = 40.0;
  p.gamma_t = 0.0;
  p.mu = 0.25;
  double xi = 0.0;
  bool sliding = true;
  // Small tangential motion: spring grows by v_t dt, force -k_t xi.
  double f = CundallStrack::force(p, xi, 0.1, 1e-3, 1.0, 100.0, sliding);
  BOOST_TEST(!sliding);
  BOOST_TEST(std::abs(xi - 1e-4) < 1e-18);
  BOOST_TEST(std::abs(f + 40.0 * 1e-4) < 1e-15);
  // Reversing motion unloads the spring symmetrically.
  f = CundallStrack::force(p, xi, -0.1, 1e-3, 1.0, 100.0, sliding);
  BOOST_TEST(std::abs(xi) < 1e-18);
  BOOST_TEST(std::abs(f) < 1e-15);
}

BOOST_AUTO_TEST_CASE(cundall_strack_slips_at_the_cap_and_resets) {
  CundallStrack::Params p;
  p.k_t = 40.0;
  p.gamma_t = 10.0;
  p.mu = 0.25;
  double xi = 0.0;
  bool sliding = false;
  const double fn = 2.0;  // cap 0.5 N
  double f = 0.0;
  for (int s = 0; s < 1000; ++s) f = CundallStrack::force(p, xi, 1.0, 1e-3, 1.0, fn, sliding);
  // Long sliding: the force sits at the cap against the motion, and the
  // spring's elastic part alone equals the cap.
  BOOST_TEST(sliding);
  BOOST_TEST(std::abs(f + 0.5) < 1e-15);
  BOOST_TEST(std::abs(p.k_t * xi + 0.5) > 0.0);
  BOOST_TEST(std::abs(p.k_t * std::abs(xi) - 0.5) < 1e-14);
  // Stop sliding: it sticks at once, from the cap, with no jump in force.
  f = CundallStrack::force(p, xi, 0.0, 1e-3, 1.0, fn, sliding);
  BOOST_TEST(!sliding);
  BOOST_TEST(std::abs(f + 0.5) < 1e-14);
  // The cap follows |F_N|: a repulsive or attractive normal force caps alike.
  double xi2 = 0.0;
  CundallStrack::force(p, xi2, 100.0, 1e-3, 1.0, -2.0, sliding);
  BOOST_TEST(sliding);
}

BOOST_AUTO_TEST_CASE(frictionless_keeps_no_history) {
  BOOST_TEST(Frictionless::history_doubles == 0);
  BOOST_TEST(CundallStrack::history_doubles == 1);
  BOOST_TEST(AreaLaw::needs_area);
  BOOST_TEST(!LinearDepthLaw::needs_area);
  BOOST_TEST(!HertzLaw::needs_area);
}

BOOST_AUTO_TEST_SUITE_END()
