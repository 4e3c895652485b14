// The two-body impact driver: its energy ratios in the lab and centre-of-mass
// frames against momentum conservation, which fixes what a pair that sticks
// must keep, and against each other where the frames coincide.
#include "polydem/core/error.hpp"
#include "polydem/simulation/impact.hpp"
#include "polydem/simulation/presets.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <limits>
#include <string>

using namespace polydem;

namespace {

// Two discs on a line, b falling onto a along -y; linear spring-dashpot with
// damping rate gamma [1/s] (no friction), Verlet at t_c / 200.
ImpactSetup discs(double ra, double rb, Vec2 va, Vec2 vb, double gamma) {
  ImpactSetup s;
  LinearDepthLaw::Params law;
  law.k_n = 1e4;
  law.gamma_n = gamma;
  s.params.contact.normal = law;
  s.params.contact.tangential = Frictionless::Params{};
  s.params.integrator = IntegratorKind::velocity_verlet;
  s.shape_a = Disc(ra);
  s.shape_b = Disc(rb);
  s.density = 1.0;
  const double m = M_PI * std::min(ra, rb) * std::min(ra, rb);
  s.params.dt = M_PI * std::sqrt(0.5 * m / law.k_n) / 200.0;
  s.pose_a = Pose(0, 0, 0);
  s.pose_b = Pose(0, ra + rb + 1e-3, 0);
  s.velocity_a = va;
  s.velocity_b = vb;
  s.time_limit = 0.5;
  return s;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(simulation_impact)

BOOST_AUTO_TEST_CASE(symmetric_pair_has_the_same_ratio_in_both_frames) {
  // Equal discs at +-v/2: the centre of mass rests, the frames coincide.
  const ImpactResult r = simulate_impact(discs(0.5, 0.5, Vec2(0, 0.5), Vec2(0, -0.5), 5.0));
  BOOST_TEST(std::string(to_string(r.outcome)) == "rebound");
  BOOST_TEST(r.energy_ratio < 0.99);  // damped
  BOOST_TEST(std::abs(r.energy_ratio_cm - r.energy_ratio) < 1e-12);
  // A head-on frictionless impact of discs: E ratio = e_n^2.
  BOOST_TEST(std::abs(r.energy_ratio_cm - r.e_n * r.e_n) < 1e-6);
}

BOOST_AUTO_TEST_CASE(a_pair_that_sticks_keeps_only_its_centre_of_mass_motion) {
  // A small disc onto a big one at rest, damped far past critical and with
  // the law's attraction unclamped: the pair sticks. Momentum conservation
  // leaves the lab frame m_b / (m_a + m_b) of the energy (1/5 here: radii
  // 1 and 0.5) and the centre-of-mass frame nothing.
  const ImpactResult r = simulate_impact(discs(1.0, 0.5, Vec2::Zero(), Vec2(0, -1.0), 2000.0));
  BOOST_TEST(std::string(to_string(r.outcome)) == "captured");
  BOOST_TEST(std::abs(r.energy_ratio - 0.2) < 1e-3, "lab frame: " << r.energy_ratio);
  BOOST_TEST(r.energy_ratio_cm < 1e-3, "cm frame: " << r.energy_ratio_cm);
}

BOOST_AUTO_TEST_CASE(an_elastic_pair_keeps_its_energy_in_both_frames) {
  // Undamped, unequal masses, the big one moving too: both ratios 1.
  const ImpactResult r = simulate_impact(discs(1.0, 0.5, Vec2(0, 0.3), Vec2(0, -1.0), 0.0));
  BOOST_TEST(std::string(to_string(r.outcome)) == "rebound");
  BOOST_TEST(std::abs(r.energy_ratio - 1.0) < 1e-4);
  BOOST_TEST(std::abs(r.energy_ratio_cm - 1.0) < 1e-4);
}

// A setup's faults are refused before a step (InvalidArgument), never
// returned as the outcome 'stopped' that a loop could store as data.
BOOST_AUTO_TEST_CASE(bad_setups_are_refused_not_stopped) {
  auto refused = [](ImpactSetup s, const char* fragment) {
    try {
      (void)simulate_impact(s);
    } catch (const InvalidArgument& e) {
      const bool found = std::string(e.what()).find(fragment) != std::string::npos;
      if (!found) BOOST_TEST_MESSAGE("got: " << e.what());
      return found;
    }
    return false;
  };
  const ImpactSetup good = discs(0.5, 0.5, Vec2(0, 0.5), Vec2(0, -0.5), 5.0);
  BOOST_TEST(to_string(simulate_impact(good).outcome) == std::string("rebound"));
  ImpactSetup s = good;
  s.params.dt = 0.0;
  BOOST_TEST(refused(s, "dt"));
  s = good;
  s.params.dt = 1.0;
  BOOST_TEST(refused(s, "exceeds the stability limit"));
  s.params.allow_unstable_dt = true;  // asked for: runs, and the guards may stop it
  BOOST_CHECK_NO_THROW((void)simulate_impact(s));
  s = good;
  s.pose_b.position.y() = std::numeric_limits<double>::quiet_NaN();
  BOOST_TEST(refused(s, "must be finite"));
  s = good;
  s.velocity_b.x() = std::numeric_limits<double>::infinity();
  BOOST_TEST(refused(s, "velocities"));
  s = good;
  s.params.contact = paper::contact_model(-1.0);
  BOOST_TEST(refused(s, "gamma_n"));
}

BOOST_AUTO_TEST_SUITE_END()
