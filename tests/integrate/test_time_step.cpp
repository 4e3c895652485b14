// Time-step advice: the closed forms of a damped oscillator's fastest rate
// (underdamped and overdamped), the recommended and the limiting step, and a
// System's advice from its stiffest contact.
#include "polydem/geometry/shapes.hpp"
#include "polydem/integrate/time_step.hpp"
#include "polydem/simulation/system.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>

using namespace polydem;

BOOST_AUTO_TEST_SUITE(integrate_time_step)

BOOST_AUTO_TEST_CASE(an_undamped_contact_is_advised_a_fiftieth_of_its_collision_time) {
  const double k = 2e3, m = 0.5, w0 = std::sqrt(k / m);
  const StepAdvice a = advise_step(k, m, 0.0, "spring");
  BOOST_TEST(a.rate == w0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(a.collision_time == M_PI / w0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(a.recommended_dt == M_PI / w0 / 50.0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(a.limit_dt == 0.5 / w0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(a.stiffest == "spring");
  BOOST_TEST(a.recommended_dt < a.limit_dt);
}

BOOST_AUTO_TEST_CASE(damping_caps_the_step_and_overdamping_raises_the_rate) {
  const double k = 400.0, m = 1e-4, w0 = std::sqrt(k / m);  // w0 = 2000 1/s
  // Underdamped (gamma/2 < w0): the rate is still w0, but gamma dt <= 0.025.
  const double gamma = 3000.0;
  const StepAdvice a = advise_step(k, m, gamma, "damped");
  BOOST_TEST(a.rate == w0, boost::test_tools::tolerance(1e-15));
  BOOST_TEST(a.recommended_dt == std::min(M_PI / w0 / 50.0, kDampedStep / gamma), boost::test_tools::tolerance(1e-15));
  BOOST_TEST(a.recommended_dt * gamma <= kDampedStep * (1.0 + 1e-15));
  // Overdamped (gamma/2 > w0): the fast root gamma/2 + sqrt(gamma^2/4 - w0^2).
  const double strong = 1e4;
  const StepAdvice b = advise_step(k, m, strong, "overdamped");
  const double fast = 0.5 * strong + std::sqrt(0.25 * strong * strong - w0 * w0);
  BOOST_TEST(b.rate == fast, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(b.limit_dt == 0.5 / fast, boost::test_tools::tolerance(1e-14));
  BOOST_TEST(b.rate > w0);
}

BOOST_AUTO_TEST_CASE(a_system_is_advised_by_its_stiffest_contact) {
  // Area law between 1 x 5 rectangles: face to face along the long side,
  // F = k_n L depth, the lightest pair's reduced mass.
  SystemParams sp;
  AreaLaw::Params law;
  law.k_n = 400.0;
  sp.contact.normal = law;
  System s(sp);
  s.add_shape(paper_rectangle(5.0), 0.1);
  const double m = 0.1 * 5.0, k = 400.0 * 5.0;
  const StepAdvice a = s.step_advice();
  BOOST_TEST(a.stiffness == k, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(a.effective_mass == 0.5 * m, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(a.rate == std::sqrt(k / (0.5 * m)), boost::test_tools::tolerance(1e-12));
  // A stiff tangential spring takes over: 3.5 k_t against the normal k.
  SystemParams stiff = sp;
  stiff.contact.tangential = CundallStrack::Params{1e4, 0.0, 0.5};
  System t(stiff);
  t.add_shape(paper_rectangle(5.0), 0.1);
  BOOST_TEST(t.step_advice().stiffness == 3.5e4, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(t.step_advice().stiffest == "tangential spring");
}

BOOST_AUTO_TEST_CASE(each_scheme_is_advised_by_its_own_rule) {
  // The same contact: the collision time and the limit are the contact's,
  // the recommended step the scheme's (t_c / steps, at most damped_step /
  // gamma), and each rule keeps gamma dt at least 6 times below the
  // scheme's damped-mode limit.
  const double k = 400.0, m = 1e-4, w0 = std::sqrt(k / m);
  for (const double gamma : {0.0, 100.0, 3000.0}) {
    const StepAdvice g = advise_step(k, m, gamma, "damped");
    for (const IntegratorKind kind :
         {IntegratorKind::gear_pc5, IntegratorKind::velocity_verlet, IntegratorKind::semi_implicit_euler}) {
      const StepRule r = step_rule(kind);
      const StepAdvice a = for_scheme(g, kind);
      BOOST_TEST(a.collision_time == g.collision_time);
      BOOST_TEST(a.limit_dt == g.limit_dt);
      double want = M_PI / w0 / r.steps_per_collision;
      if (gamma > 0.0) want = std::min(want, r.damped_step / gamma);
      BOOST_TEST(a.recommended_dt == want, boost::test_tools::tolerance(1e-15));
      BOOST_TEST(a.recommended_dt < a.limit_dt);
      BOOST_TEST(r.damped_step * 6.0 <= r.damped_limit * (1.0 + 1e-12));
      BOOST_TEST(advise_step(k, m, gamma, "damped", kind).recommended_dt == a.recommended_dt);
    }
  }
  BOOST_TEST(step_rule(IntegratorKind::gear_pc5).steps_per_collision == 50.0);  // the paper's step
  BOOST_TEST(step_rule(IntegratorKind::velocity_verlet).steps_per_collision == 20.0);
  // A System is advised by its own scheme's rule.
  SystemParams sp;
  AreaLaw::Params law;
  law.k_n = 400.0;
  law.gamma_n = 1e3;
  sp.contact.normal = law;
  sp.integrator = IntegratorKind::velocity_verlet;
  System s(sp);
  s.add_shape(paper_rectangle(5.0), 0.1);
  const StepAdvice a = s.step_advice();
  BOOST_TEST(a.recommended_dt == std::min(a.collision_time / 20.0, 0.15 / 1e3), boost::test_tools::tolerance(1e-15));
}

BOOST_AUTO_TEST_SUITE_END()
