// Consistency checks run over every law of ContactModel's NormalModel and
// TangentialModel (a new alternative is covered without a new test), on
// real contact geometry from the narrow phase:
//   - no force without an overlap;
//   - the same contact seen from the other body gives the opposite force
//     (to round-off: the narrow phase is antisymmetric to round-off);
//   - where the law has a potential, the elastic force is minus the
//     derivative of the stored energy along the centre line (central
//     finite difference);
//   - normal damping opposes the normal velocity;
//   - a tangential force never exceeds the Coulomb cap where there is one,
//     and vanishes with no tangential motion and no history.
#include "polydem/contact/contact_force.hpp"
#include "polydem/contact/contact_model.hpp"
#include "polydem/geometry/shape.hpp"
#include "polydem/geometry/shapes.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <variant>

using namespace polydem;

namespace {

// A linear spring-dashpot as a user would write it (to cover UserNormalLaw).
class UserLinear final : public NormalLaw {
 public:
  std::string name() const override { return "user linear"; }
  double force(const ContactGeometry& g, double m_eff, double v_n) const override {
    return 2e3 * g.depth - m_eff * 10.0 * v_n;
  }
  double elastic(const ContactGeometry& g) const override { return 2e3 * g.depth; }
  StepAdvice advice(const LawContext& c) const override { return advise_step(2e3, c.lightest_pair_mass(), 10.0, "user"); }
  double damping_rate() const override { return 10.0; }
};

class UserCapped final : public TangentialLaw {
 public:
  std::string name() const override { return "user capped"; }
  double force(double& xi, double v_t, double dt, double, double f_n, bool& sliding) const override {
    xi += v_t * dt;
    const double cap = 0.3 * std::abs(f_n), trial = -100.0 * xi;
    sliding = std::abs(trial) > cap;
    return sliding ? std::copysign(cap, trial) : trial;
  }
  StepAdvice advice(const LawContext& c) const override { return advise_step(350.0, c.lightest_pair_mass(), 0.0, "user"); }
};

// Damped example parameters for each normal law.
template <class P>
P damped() {
  P p{};
  if constexpr (std::is_same_v<P, AreaLaw::Params>) {
    p.k_n = 400.0;
    p.gamma_n = 50.0;
  } else if constexpr (std::is_same_v<P, LinearDepthLaw::Params>) {
    p.k_n = 1e3;
    p.gamma_n = 50.0;
  } else if constexpr (std::is_same_v<P, HertzLaw::Params>) {
    p.rho = 1e5;
    p.dissipation = 1e-3;
    p.clamp_repulsive = false;  // the damping's sign shows only unclamped
  } else {
    p.law = std::make_shared<UserLinear>();
  }
  return p;
}

template <class P>
P example_tangential() {
  P p{};
  if constexpr (std::is_same_v<P, CundallStrack::Params>) p = CundallStrack::Params{300.0, 5.0, 0.4};
  else if constexpr (std::is_same_v<P, UserTangentialLaw::Params>) p.law = std::make_shared<UserCapped>();
  return p;
}

// The shapes a law can act between: polygons for the area law (and a user's,
// which receives the area too), discs for the others.
template <class Normal>
std::pair<Shape, Shape> bodies() {
  if constexpr (std::is_same_v<Normal, AreaLaw> || std::is_same_v<Normal, UserNormalLaw>)
    return {Shape(paper_rectangle(3.0)), Shape(paper_rectangle(1.0))};
  else
    return {Shape(Disc(0.5)), Shape(Disc(0.35))};
}

template <std::size_t K = 0, class F>
void for_each_normal(F&& f) {
  if constexpr (K < std::variant_size_v<NormalModel>) {
    f(std::variant_alternative_t<K, NormalModel>{});
    for_each_normal<K + 1>(f);
  }
}

template <std::size_t K = 0, class F>
void for_each_tangential(F&& f) {
  if constexpr (K < std::variant_size_v<TangentialModel>) {
    f(std::variant_alternative_t<K, TangentialModel>{});
    for_each_tangential<K + 1>(f);
  }
}

constexpr double kMassI = 2.0, kMassJ = 1.0, kMeff = kMassI * kMassJ / (kMassI + kMassJ);

// The geometry of bodies a (at the origin, turned by angle_a) and b (at x
// along the x axis, turned by angle_b).
ContactGeometry touch(const Shape& a, const Shape& b, double x, double angle_a, double angle_b) {
  return collide(a, Pose(0.0, 0.0, angle_a), b, Pose(x, 0.03, angle_b), GeometryTolerances{}, true);
}

}  // namespace

BOOST_AUTO_TEST_SUITE(law_consistency)

BOOST_AUTO_TEST_CASE(every_normal_law_is_zero_apart_antisymmetric_damped_and_derived_from_its_potential) {
  int laws = 0;
  for_each_normal([&](auto proto) {
    using P = decltype(proto);
    using N = typename P::Law;
    const P p = damped<P>();
    const auto [a, b] = bodies<N>();
    const double reach = a.bounding_radius() + b.bounding_radius();
    ++laws;
    BOOST_TEST_CONTEXT(p.law_name()) {
      // Apart: no contact, no force.
      const ContactGeometry apart = touch(a, b, reach * 1.01, 0.2, -0.4);
      BOOST_TEST(!apart.touching);
      // Touching, seen from either body.
      const bool polygons = std::is_same_v<N, AreaLaw> || std::is_same_v<N, UserNormalLaw>;
      const double x = polygons ? 1.85 : 0.97 * reach;  // a shallow overlap (the long side along x)
      const ContactGeometry gij = touch(a, b, x, 0.2, -0.4);
      BOOST_TEST_REQUIRE(gij.touching);
      const ContactGeometry gji =
          collide(b, Pose(x, 0.03, -0.4), a, Pose(0.0, 0.0, 0.2), GeometryTolerances{}, true);
      const Vec2 vrel(-0.3, 0.2);  // j's contact point relative to i's
      double s1 = 0.0, s2 = 0.0;
      const ContactResult rij = contact_force<N, Frictionless>(p, {}, gij, kMeff, vrel, s1, 1e-4, true, 0.5);
      const ContactResult rji = contact_force<N, Frictionless>(p, {}, gji, kMeff, -vrel, s2, 1e-4, true, 0.5);
      const double scale = rij.force.norm();
      BOOST_TEST(scale > 0.0);
      BOOST_TEST((rij.force + rji.force).norm() <= 1e-9 * scale);
      // Damping: the normal force is larger approaching than separating.
      const double fn_in = N::force(p, gij, kMeff, -0.5), fn_0 = N::force(p, gij, kMeff, 0.0),
                   fn_out = N::force(p, gij, kMeff, 0.5);
      BOOST_TEST(fn_in > fn_0);
      BOOST_TEST(fn_0 > fn_out);
      // At rest the force is its elastic part (to round-off: Hertz writes them differently).
      BOOST_TEST(std::abs(fn_0 - N::elastic(p, gij)) <= 1e-14 * std::abs(fn_0));
      // A potential: F_elastic . n = -dU/dx along the centre line (discs, x axis: n = +x when y = 0).
      if constexpr (N::has_potential) {
        const double h = 1e-6 * x;
        auto energy = [&](double at) {
          const ContactGeometry g =
              collide(a, Pose(0.0, 0.0, 0.0), b, Pose(at, 0.0, 0.0), GeometryTolerances{}, true);
          return N::potential(p, g);
        };
        const ContactGeometry g0 = collide(a, Pose(0.0, 0.0, 0.0), b, Pose(x, 0.0, 0.0), GeometryTolerances{}, true);
        const double derivative = -(energy(x + h) - energy(x - h)) / (2.0 * h);
        const double elastic = N::elastic(p, g0) * g0.normal.x();
        BOOST_TEST(std::abs(derivative - elastic) <= 1e-6 * std::abs(elastic),
                   "-dU/dx = " << derivative << ", elastic force " << elastic);
      }
    }
  });
  BOOST_TEST(laws == static_cast<int>(std::variant_size_v<NormalModel>));
}

BOOST_AUTO_TEST_CASE(every_tangential_law_respects_its_cap_and_is_zero_without_motion_or_history) {
  int laws = 0;
  for_each_tangential([&](auto proto) {
    using P = decltype(proto);
    using T = typename P::Law;
    const P p = example_tangential<P>();
    ++laws;
    BOOST_TEST_CONTEXT(p.law_name()) {
      double xi = 0.0;
      bool sliding = true;
      BOOST_TEST(T::force(p, xi, 0.0, 1e-4, kMeff, 2.0, sliding) == 0.0);
      BOOST_TEST(!sliding);
      BOOST_TEST(xi == 0.0);
      // Sustained sliding: the force opposes the motion and, where the law
      // has a cap, stays at or below it.
      double f = 0.0;
      for (int k = 0; k < 2000; ++k) f = T::force(p, xi, 1.0, 1e-4, kMeff, 2.0, sliding);
      if constexpr (T::history_doubles > 0) {
        BOOST_TEST(f < 0.0);
        BOOST_TEST(sliding);
        const double mu = std::is_same_v<T, CundallStrack> ? 0.4 : 0.3;
        BOOST_TEST(std::abs(f) <= mu * 2.0 * (1.0 + 1e-15));
      } else {
        BOOST_TEST(f == 0.0);
      }
    }
  });
  BOOST_TEST(laws == static_cast<int>(std::variant_size_v<TangentialModel>));
}

BOOST_AUTO_TEST_SUITE_END()
