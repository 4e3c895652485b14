// Contact laws defined outside the library (here, in a test): a System runs
// with them without any change to lib/. Written as the built-in linear
// spring-dashpot and Cundall-Strack laws, they must give the built-in laws'
// trajectories bit for bit; their parameters are checked as the built-in
// ones are.
#include "polydem/contact/user_laws.hpp"
#include "polydem/core/error.hpp"
#include "polydem/simulation/state_hash.hpp"
#include "polydem/simulation/system.hpp"
#include "support/random_pairs.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <memory>
#include <string>

using namespace polydem;

namespace {

// F_N = k delta - m_eff gamma v_n, the same arithmetic as LinearDepthLaw.
class MySpringDashpot final : public NormalLaw {
 public:
  MySpringDashpot(double k, double gamma) : k_(k), gamma_(gamma) {}
  std::string name() const override { return "my spring-dashpot"; }
  double force(const ContactGeometry& g, double m_eff, double v_n) const override {
    return k_ * g.depth - m_eff * gamma_ * v_n;
  }
  double elastic(const ContactGeometry& g) const override { return k_ * g.depth; }
  std::vector<LawParameter> parameters() const override {
    return {{"k", "N/m", k_, 0.0, INFINITY, true}, {"gamma", "1/s", gamma_, 0.0, 1e9, false}};
  }
  StepAdvice advice(const LawContext& c) const override {
    return advise_step(k_, c.lightest_pair_mass(), gamma_, "my spring-dashpot");
  }
  double damping_rate() const override { return gamma_; }

 private:
  double k_, gamma_;
};

// The Cundall-Strack spring with its Coulomb cap, written out again.
class MyFriction final : public TangentialLaw {
 public:
  MyFriction(double k, double gamma, double mu) : k_(k), gamma_(gamma), mu_(mu) {}
  std::string name() const override { return "my friction"; }
  double force(double& xi, double v_t, double dt, double m_eff, double f_n, bool& sliding) const override {
    xi += v_t * dt;
    const double trial = -k_ * xi - m_eff * gamma_ * v_t;
    const double cap = mu_ * std::abs(f_n);
    sliding = std::abs(trial) > cap;
    if (!sliding) return trial;
    xi = k_ > 0.0 ? -std::copysign(cap / k_, trial) : 0.0;
    return std::copysign(cap, trial);
  }
  StepAdvice advice(const LawContext& c) const override {
    return advise_step(3.5 * k_, c.lightest_pair_mass(), gamma_, "my friction");
  }

 private:
  double k_, gamma_, mu_;
};

// Discs of two sizes in a walled box, on a grid, with random velocities.
System disc_gas(const ContactModel& model, Stepping stepping) {
  SystemParams sp;
  sp.box = Box::walls(12.0, 12.0);
  sp.contact = model;
  sp.dt = 1e-4;
  sp.stepping = stepping;
  System s(sp);
  const std::uint32_t shapes[] = {s.add_shape(Disc(0.5), 1.0), s.add_shape(Disc(0.35), 1.0)};
  polydem::testing::Rng rng(5);
  for (int k = 0; k < 36; ++k)
    s.add_particle(shapes[k % 2], Pose(1.3 * (k % 6) + 0.65, 1.3 * (k / 6) + 0.65, rng.uniform(-3, 3)),
                   Vec2(rng.uniform(-4, 4), rng.uniform(-4, 4)), rng.uniform(-2, 2));
  return s;
}

}  // namespace

BOOST_AUTO_TEST_CASE(a_law_written_outside_the_library_runs_the_built_in_trajectory_bit_for_bit) {
  ContactModel built_in;
  LinearDepthLaw::Params lp;
  lp.k_n = 1e3;
  lp.gamma_n = 20.0;
  built_in.normal = lp;
  built_in.tangential = CundallStrack::Params{300.0, 5.0, 0.4};
  ContactModel mine;
  mine.normal = UserNormalLaw::Params{std::make_shared<MySpringDashpot>(1e3, 20.0)};
  mine.tangential = UserTangentialLaw::Params{std::make_shared<MyFriction>(300.0, 5.0, 0.4)};
  for (const Stepping stepping : {Stepping::brute_force, Stepping::activity}) {
    System a = disc_gas(built_in, stepping), b = disc_gas(mine, stepping);
    std::size_t sliding = 0;
    for (int k = 0; k < 50; ++k) {
      a.run(100);
      b.run(100);
      sliding += b.contact_stats().sliding;
    }
    BOOST_TEST_CONTEXT(to_string(stepping)) {
      BOOST_TEST(a.collisions() > 10u);
      BOOST_TEST(b.collisions() == a.collisions());
      BOOST_TEST(state_hash(b) == state_hash(a));
      BOOST_TEST(b.step_advice().recommended_dt == a.step_advice().recommended_dt);
      BOOST_TEST(std::isnan(b.contact_stats().elastic_energy));  // a user law reports no potential
    }
    BOOST_TEST_MESSAGE(to_string(stepping) << ": " << a.collisions() << " collisions, " << sliding
                                           << " sliding contact-samples");
  }
}

BOOST_AUTO_TEST_CASE(a_user_law_is_checked_like_a_built_in_one) {
  SystemParams sp;
  sp.contact.normal = UserNormalLaw::Params{std::make_shared<MySpringDashpot>(-5.0, 1.0)};
  try {
    System s(sp);
    BOOST_FAIL("a negative stiffness was accepted");
  } catch (const InvalidArgument& e) {
    BOOST_TEST(std::string(e.what()).find("k = -5 is out of range; allowed: finite and > 0 N/m") != std::string::npos,
               e.what());
  }
  sp.contact.normal = UserNormalLaw::Params{};  // no law at all
  BOOST_CHECK_THROW(System{sp}, InvalidArgument);
  sp.contact.normal = AreaLaw::Params{};
  sp.contact.tangential = UserTangentialLaw::Params{};
  BOOST_CHECK_THROW(System{sp}, InvalidArgument);
}

// The built-in laws' checks, as a scene file and a program both see them.
BOOST_AUTO_TEST_CASE(built_in_laws_name_the_parameter_its_range_and_unit) {
  struct Case {
    ContactModel model;
    const char* expected;
  };
  ContactModel area, hertz, friction, gamma;
  std::get<AreaLaw::Params>(area.normal).k_n = 0.0;
  HertzLaw::Params h;
  h.dissipation = -1e-3;
  hertz.normal = h;
  friction.tangential = CundallStrack::Params{40.0, 0.0, 101.0};
  std::get<AreaLaw::Params>(gamma.normal).gamma_n = NAN;
  const Case cases[] = {
      {area, "AreaLaw: k_n = 0 is out of range; allowed: finite and > 0 N/m^2"},
      {hertz, "HertzLaw: dissipation = -0.001 is out of range; allowed: finite and >= 0 s"},
      {friction, "CundallStrack: mu = 101 is out of range; allowed: 0 to 100"},
      {gamma, "AreaLaw: gamma_n = nan is out of range; allowed: 0 to 1e9 1/s"},
  };
  for (const Case& c : cases) {
    try {
      c.model.validate();
      BOOST_ERROR("accepted: " << c.expected);
    } catch (const InvalidArgument& e) {
      BOOST_TEST(std::string(e.what()).find(c.expected) != std::string::npos, e.what());
    }
  }
}
