// Integrators on a smooth problem with a closed form: the damped harmonic
// oscillator x'' = -(k x + c x')/m. The observed order of each scheme must
// match theory (the force depends on velocity, as DEM damping does).
#include "polydem/integrate/integrator.hpp"
#include "polydem/integrate/time_step.hpp"

#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>

using namespace polydem;

namespace {

constexpr double kK = 4.0, kC = 0.3, kM = 1.0, kT = 3.0;

double exact(double t) {
  const double w0 = std::sqrt(kK / kM), g = kC / kM, wd = std::sqrt(w0 * w0 - g * g / 4);
  return std::exp(-g * t / 2) * (std::cos(wd * t) + g / (2 * wd) * std::sin(wd * t));
}

// Error at time kT from x(0) = 1, v(0) = 0.
double error(IntegratorKind kind, double dt, bool exact_start) {
  Particles p;
  p.push_back(0, kM, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  auto in = make_integrator(kind);
  in->reset(p);
  p.fx[0] = -kK * p.x[0];
  if (exact_start) {
    // Derivatives of x at t = 0 from the equation itself.
    const double a = -kK / kM, j = -kC * a / kM, x4 = (-kK * a - kC * j) / kM, x5 = (-kK * j - kC * x4) / kM;
    dynamic_cast<GearPC5&>(*in).set_derivatives(p, 0, 0, dt, {a, j, x4, x5});
  }
  const long n = std::lround(kT / dt);
  for (long s = 0; s < n; ++s) {
    in->predict(p, dt, false);
    p.fx[0] = -kK * p.x[0] - kC * p.vx[0];
    in->correct(p, dt, false);
  }
  return std::abs(p.x[0] - exact(kT));
}

double observed_order(IntegratorKind kind, bool exact_start) {
  const double e1 = error(kind, 0.01, exact_start), e2 = error(kind, 0.005, exact_start);
  return std::log2(e1 / e2);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(integrate_integrator)

BOOST_AUTO_TEST_CASE(gear_pc5_is_fifth_order) {
  const double p = observed_order(IntegratorKind::gear_pc5, true);
  BOOST_TEST_MESSAGE("Gear PC5 observed order " << p);
  BOOST_TEST(p > 4.7);
  BOOST_TEST(p < 5.3);
  BOOST_TEST(error(IntegratorKind::gear_pc5, 0.005, true) < 1e-11);
}

BOOST_AUTO_TEST_CASE(gear_start_from_zero_history_costs_order) {
  // With the derivative history at zero the first step leaves an O(dt)
  // velocity error: first order overall. (DEM bodies start in free flight,
  // where zero is exact.)
  const double p = observed_order(IntegratorKind::gear_pc5, false);
  BOOST_TEST(p > 0.9);
  BOOST_TEST(p < 1.2);
}

BOOST_AUTO_TEST_CASE(velocity_verlet_is_second_order) {
  const double p = observed_order(IntegratorKind::velocity_verlet, false);
  BOOST_TEST_MESSAGE("velocity Verlet observed order " << p);
  BOOST_TEST(p > 1.9);
  BOOST_TEST(p < 2.1);
}

BOOST_AUTO_TEST_CASE(semi_implicit_euler_is_first_order) {
  const double p = observed_order(IntegratorKind::semi_implicit_euler, false);
  BOOST_TEST(p > 0.9);
  BOOST_TEST(p < 1.1);
}

BOOST_AUTO_TEST_CASE(free_flight_is_exact) {
  for (auto kind : {IntegratorKind::gear_pc5, IntegratorKind::velocity_verlet, IntegratorKind::semi_implicit_euler}) {
    Particles p;
    p.push_back(0, 2.0, 1.0, 1.0, -2.0, 0.5, 0.25, -0.125, 3.0);
    auto in = make_integrator(kind);
    in->reset(p);
    for (int s = 0; s < 1024; ++s) {
      in->predict(p, 1.0 / 1024, true);
      p.fx[0] = p.fy[0] = p.torque[0] = 0.0;
      in->correct(p, 1.0 / 1024, true);
    }
    BOOST_TEST(std::abs(p.x[0] - 1.25) < 1e-14);
    BOOST_TEST(std::abs(p.y[0] + 2.125) < 1e-14);
    BOOST_TEST(std::abs(p.angle[0] - 3.5) < 1e-14);
    BOOST_TEST(p.vx[0] == 0.25);
    BOOST_TEST(p.omega[0] == 3.0);
  }
}

BOOST_AUTO_TEST_CASE(gear_rescales_history_when_dt_changes) {
  // Halving dt mid-run must not disturb the trajectory beyond the scheme's error.
  Particles p;
  p.push_back(0, kM, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  GearPC5 g;
  g.reset(p);
  const double a = -kK / kM, j = -kC * a / kM, x4 = (-kK * a - kC * j) / kM, x5 = (-kK * j - kC * x4) / kM;
  g.set_derivatives(p, 0, 0, 0.01, {a, j, x4, x5});
  double t = 0.0;
  for (int s = 0; s < 150; ++s, t += 0.01) {
    g.predict(p, 0.01, false);
    p.fx[0] = -kK * p.x[0] - kC * p.vx[0];
    g.correct(p, 0.01, false);
  }
  for (int s = 0; s < 300; ++s, t += 0.005) {
    g.predict(p, 0.005, false);
    p.fx[0] = -kK * p.x[0] - kC * p.vx[0];
    g.correct(p, 0.005, false);
  }
  BOOST_TEST(std::abs(p.x[0] - exact(3.0)) < 1e-9);
}

BOOST_AUTO_TEST_CASE(step_advice_matches_the_oscillator) {
  const StepAdvice a = advise_step(100.0, 1.0, 0.0, "test");
  BOOST_TEST(std::abs(a.rate - 10.0) < 1e-14);
  BOOST_TEST(std::abs(a.collision_time - M_PI / 10.0) < 1e-14);
  BOOST_TEST(std::abs(a.recommended_dt - M_PI / 500.0) < 1e-14);
  // Overdamped: the fast rate gamma/2 + sqrt(gamma^2/4 - w0^2) governs.
  const StepAdvice o = advise_step(100.0, 1.0, 1000.0, "test");
  BOOST_TEST(std::abs(o.rate - (500.0 + std::sqrt(500.0 * 500.0 - 100.0))) < 1e-9);
}

namespace {

// Per-step growth of the velocity of a pure damping mode v' = -lambda v
// (no spring) at x = lambda dt: the ratio |v_n / v_(n-1)| once the
// dominant mode has taken over.
double damped_growth(IntegratorKind kind, double x) {
  Particles p;
  p.push_back(0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0);
  auto in = make_integrator(kind);
  in->reset(p);
  const double dt = 1e-3, lambda = x / dt;
  p.fx[0] = -lambda * p.vx[0];
  in->initialize(p, dt, false);
  double before = 1.0;
  for (int s = 0; s < 120; ++s) {
    before = p.vx[0];
    in->predict(p, dt, false);
    p.fx[0] = -lambda * p.vx[0];  // at the predicted velocity, as DEM damping
    in->correct(p, dt, false);
  }
  return std::abs(p.vx[0] / before);
}

}  // namespace

// Where each scheme turns unstable on a damped mode (docs/TIME_STEP.md):
// strong damping in clusters has modes several times gamma_N, so this, not
// the collision time, limits the step there. Velocity Verlet (the force at
// the extrapolated velocity) maps (v, a dt) by [[1 - x/2, (1 - x)/2],
// [-x, -x]], spectral radius < 1 for x = lambda dt < 1; semi-implicit Euler
// by 1 - x (stable to x < 2); Gear PC5 turns unstable at x = 0.164.
BOOST_AUTO_TEST_CASE(damped_modes_are_stable_below_each_schemes_limit) {
  for (const double x : {0.1, 0.3, 0.6, 0.9, 0.99, 1.05, 1.5}) {
    const double tr = 1.0 - 1.5 * x, det = -0.5 * x, disc = tr * tr - 4.0 * det;
    const double radius = std::max(std::abs(0.5 * (tr + std::sqrt(disc))), std::abs(0.5 * (tr - std::sqrt(disc))));
    const double v = damped_growth(IntegratorKind::velocity_verlet, x);
    BOOST_TEST(v == radius, boost::test_tools::tolerance(1e-6));
    BOOST_TEST((v < 1.0) == (x < 1.0), "Verlet at lambda dt = " << x << ": growth " << v);
  }
  for (const double x : {0.1, 0.5, 1.5, 1.9, 2.1}) {
    const double e = damped_growth(IntegratorKind::semi_implicit_euler, x);
    BOOST_TEST(e == std::abs(1.0 - x), boost::test_tools::tolerance(1e-9));
  }
  // Gear's limit, 0.164 (docs/TIME_STEP.md; step_rule()'s damped_limit 0.16
  // sits just below it, and the lever-arm test in test_system.cpp relies on it).
  BOOST_TEST(damped_growth(IntegratorKind::gear_pc5, 0.10) < 1.0);
  BOOST_TEST(damped_growth(IntegratorKind::gear_pc5, step_rule(IntegratorKind::gear_pc5).damped_limit) < 1.0);
  BOOST_TEST(damped_growth(IntegratorKind::gear_pc5, 0.167) > 1.0);
  BOOST_TEST(damped_growth(IntegratorKind::gear_pc5, 0.25) > 1.0);
}

BOOST_AUTO_TEST_SUITE_END()
