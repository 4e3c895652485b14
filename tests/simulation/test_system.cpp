// System: conservation laws, closed-form collisions, periodic images, springs
// across wraps, and the guards that refuse or stop a run.
#include "polydem/core/error.hpp"
#include "polydem/geometry/shapes.hpp"
#include "polydem/geometry/voronoi.hpp"
#include "polydem/simulation/impact.hpp"
#include "polydem/simulation/initial_state.hpp"
#include "polydem/simulation/presets.hpp"
#include "polydem/simulation/system.hpp"
#include "support/random_pairs.hpp"

#include <boost/test/unit_test.hpp>

#include <cmath>
#include <functional>
#include <sstream>
#include <string>

using namespace polydem;
using polydem::testing::Rng;

namespace {

// A small, dense gas of mixed shapes (rectangles, a Voronoi cell, a disc) so
// that many contacts happen within a few hundred steps.
System mixed_gas(const Box& box, IntegratorKind integ, bool friction, std::uint64_t seed, int n = 40) {
  SystemParams sp;
  sp.box = box;
  sp.integrator = integ;
  AreaLaw::Params law;
  law.k_n = 4e2;
  law.gamma_n = 50.0;
  sp.contact.normal = law;
  if (friction) sp.contact.tangential = CundallStrack::Params{40.0, 50.0 / 3.0, 0.25};
  sp.dt = 2e-4;
  sp.guards.interval = 50;
  System s(sp);
  VoronoiParams vp;
  vp.seed = seed;
  const auto cells = voronoi_polygons(vp);
  const std::uint32_t shapes[] = {s.add_shape(paper_rectangle(1.0), 0.1), s.add_shape(paper_rectangle(3.0), 0.1),
                                  s.add_shape(cells[3], 0.1), s.add_shape(Disc(0.6), 0.1)};
  Rng rng(seed);
  // On a loose grid so that nothing overlaps at the start.
  const int cols = 8;
  for (int k = 0; k < n; ++k) {
    const double x = 4.0 * (k % cols) + 2.0, y = 4.0 * (k / cols) + 2.0;
    s.add_particle(shapes[k % 4], Pose(x, y, rng.uniform(-M_PI, M_PI)),
                   Vec2(rng.uniform(-3, 3), rng.uniform(-3, 3)), rng.uniform(-2, 2));
  }
  return s;
}

double momentum_scale(const System& s) {
  double m = 0.0;
  for (std::size_t i = 0; i < s.particles().size(); ++i)
    m += s.particles().mass[i] * std::hypot(s.particles().vx[i], s.particles().vy[i]);
  return m;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(simulation_system)

BOOST_AUTO_TEST_CASE(momentum_is_conserved_every_step) {
  for (bool friction : {false, true}) {
    System s = mixed_gas(Box::periodic(32.0, 22.0), IntegratorKind::gear_pc5, friction, 5);
    const Vec2 p0 = s.momentum();
    const double scale = momentum_scale(s);
    std::size_t contacts = 0;
    double worst = 0.0;
    for (int k = 0; k < 3000; ++k) {
      s.step();
      contacts += s.contact_stats().contacts;
      worst = std::max(worst, (s.momentum() - p0).norm() / scale);
    }
    BOOST_TEST_MESSAGE("momentum drift " << worst << " over " << contacts << " contact-steps");
    BOOST_TEST(contacts > 500u);
    BOOST_TEST(worst < 1e-13);
  }
}

BOOST_AUTO_TEST_CASE(angular_momentum_is_conserved_in_an_open_domain) {
  // Velocity Verlet conserves it to round-off (every kick applies equal and
  // opposite forces at one point); Gear to its truncation error.
  for (auto integ : {IntegratorKind::velocity_verlet, IntegratorKind::gear_pc5}) {
    System s = mixed_gas(Box::open(), integ, true, 6);
    const double l0 = s.angular_momentum();
    double lscale = 0.0;
    for (std::size_t i = 0; i < s.particles().size(); ++i) {
      const auto& p = s.particles();
      lscale += p.mass[i] * std::hypot(p.x[i], p.y[i]) * std::hypot(p.vx[i], p.vy[i]) + p.inertia[i] * std::abs(p.omega[i]);
    }
    std::size_t contacts = 0;
    for (int k = 0; k < 3000; ++k) {
      s.step();
      contacts += s.contact_stats().contacts;
    }
    const double drift = std::abs(s.angular_momentum() - l0) / lscale;
    BOOST_TEST_MESSAGE(to_string(integ) << ": angular momentum drift " << drift);
    BOOST_TEST(contacts > 300u);
    BOOST_TEST(drift < (integ == IntegratorKind::velocity_verlet ? 1e-13 : 1e-6));
  }
}

BOOST_AUTO_TEST_CASE(elastic_disc_collision_conserves_energy) {
  // gamma = 0, mu = 0, linear law: energy before = after, to the integrator's
  // accuracy, improving with dt at the scheme's rate (the onset of contact
  // is not smooth, so the rate is that of a kink: at least first order).
  double prev = 0.0;
  for (double dt : {2e-4, 1e-4, 5e-5}) {
    SystemParams sp;
    sp.dt = dt;
    LinearDepthLaw::Params lp;
    lp.k_n = 1e3;
    sp.contact.normal = lp;
    System s(sp);
    const auto d = s.add_shape(Disc(0.5), 1.0);
    s.add_particle(d, Pose(0, 0, 0), Vec2(1.0, 0.0));
    s.add_particle(d, Pose(1.05, 0.3, 0), Vec2(-1.0, 0.0));
    const double e0 = s.translational_energy() + s.rotational_energy();
    s.run(static_cast<std::uint64_t>(0.2 / dt));
    BOOST_TEST(s.contact_stats().contacts == 0u);  // the collision is over
    const double err = std::abs(s.translational_energy() + s.rotational_energy() - e0) / e0;
    BOOST_TEST_MESSAGE("dt " << dt << " relative energy error " << err);
    BOOST_TEST(err < 1e-4);
    if (prev > 0) BOOST_TEST(err < 0.6 * prev);
    prev = err;
  }
}

BOOST_AUTO_TEST_CASE(linear_disc_restitution_matches_closed_form) {
  // Head-on: m_eff x'' = -k x - m_eff gamma x' while in contact, so
  // e = exp(-gamma t_c / 2), t_c = pi / sqrt(k/m_eff - gamma^2/4).
  const double k = 1e3, gamma = 20.0, m = M_PI * 0.25, meff = m / 2;
  const double tc = M_PI / std::sqrt(k / meff - gamma * gamma / 4);
  SystemParams sp;
  sp.dt = tc / 2000;
  LinearDepthLaw::Params lp;
  lp.k_n = k;
  lp.gamma_n = gamma;
  sp.contact.normal = lp;
  System s(sp);
  const auto d = s.add_shape(Disc(0.5), 1.0);
  s.add_particle(d, Pose(0, 0, 0), Vec2(0.5, 0.0));
  s.add_particle(d, Pose(1.0 + 1e-3, 0, 0), Vec2(-0.5, 0.0));
  s.run(static_cast<std::uint64_t>(3 * tc / sp.dt));
  const double e = (s.particles().vx[1] - s.particles().vx[0]) / 1.0;
  BOOST_TEST(std::abs(e / std::exp(-gamma * tc / 2) - 1.0) < 2e-3);
}

BOOST_AUTO_TEST_CASE(periodic_images_interact_through_corners) {
  // Two discs overlapping only through the box corner feel the same force as
  // the same pair placed side by side in the middle.
  auto force_on_1 = [](const Vec2& a, const Vec2& b) {
    SystemParams sp;
    sp.box = Box::periodic(20.0, 20.0);
    LinearDepthLaw::Params lp;
    sp.contact.normal = lp;
    sp.dt = 1e-4;
    System s(sp);
    const auto d = s.add_shape(Disc(0.5), 1.0);
    s.add_particle(d, Pose(a, 0));
    s.add_particle(d, Pose(b, 0));
    s.step();
    return Vec2(s.particles().fx[1], s.particles().fy[1]);
  };
  const Vec2 corner = force_on_1(Vec2(0.3, 0.2), Vec2(19.7, 19.6));
  const Vec2 middle = force_on_1(Vec2(10.3, 10.2), Vec2(9.7, 9.6));
  BOOST_TEST(corner.norm() > 1.0);
  BOOST_TEST((corner - middle).norm() < 1e-9 * middle.norm());
}

// A particle moved from outside is where it was put, the next step sees it
// there (both steppings: a disc put onto another is pushed off it as a disc
// placed there from the start is), and bad poses are refused.
BOOST_AUTO_TEST_CASE(set_pose_moves_a_particle_for_the_next_steps) {
  for (const Stepping stepping : {Stepping::brute_force, Stepping::activity}) {
    auto make = [&](const Vec2& second) {
      SystemParams sp;
      sp.box = Box::periodic(20.0, 20.0);
      sp.contact.normal = LinearDepthLaw::Params{};
      sp.dt = 1e-4;
      sp.stepping = stepping;
      System s(sp);
      const auto d = s.add_shape(Disc(0.5), 1.0);
      s.add_particle(d, Pose(10.0, 10.0, 0.0));
      s.add_particle(d, Pose(second, 0.0));
      return s;
    };
    System moved = make(Vec2(3.0, 3.0));  // far at first
    moved.run(50);
    moved.set_pose(moved.index_of(1), Pose(10.9 + 20.0, 10.0, 0.3));  // one box length off: wrapped
    BOOST_TEST(moved.particles().x[moved.index_of(1)] == 10.9, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(moved.particles().angle[moved.index_of(1)] == 0.3);
    System placed = make(Vec2(10.9, 10.0));
    moved.run(200);
    placed.run(200);
    const double gap_moved = moved.particles().x[moved.index_of(1)] - moved.particles().x[moved.index_of(0)];
    const double gap_placed = placed.particles().x[placed.index_of(1)] - placed.particles().x[placed.index_of(0)];
    BOOST_TEST(gap_moved > 0.93);  // pushed apart from 0.9 (0.947 after 0.02 s)
    BOOST_TEST(gap_moved == gap_placed, boost::test_tools::tolerance(1e-9));
    BOOST_CHECK_THROW(moved.set_pose(0, Pose(NAN, 1.0, 0.0)), InvalidArgument);
    BOOST_CHECK_THROW(moved.set_pose(7, Pose(1.0, 1.0, 0.0)), InvalidArgument);
  }
  SystemParams walled;
  walled.box = Box::walls(10.0, 10.0);
  System w(walled);
  w.add_particle(w.add_shape(Disc(0.5), 1.0), Pose(5.0, 5.0, 0.0));
  BOOST_CHECK_EXCEPTION(w.set_pose(0, Pose(11.0, 5.0, 0.0)), InvalidArgument, [](const InvalidArgument& e) {
    return std::string(e.what()).find("outside the walls") != std::string::npos;
  });
}

BOOST_AUTO_TEST_CASE(spring_survives_a_wrap) {
  // A sticking frictional pair slides across the periodic boundary together:
  // its spring is kept (same pair key) rather than reset.
  SystemParams sp;
  sp.box = Box::periodic(20.0, 20.0);
  LinearDepthLaw::Params lp;
  lp.k_n = 1e3;
  sp.contact.normal = lp;
  sp.contact.tangential = CundallStrack::Params{100.0, 0.0, 10.0};
  sp.dt = 1e-4;
  sp.neighbours.skin = 0.2;
  System s(sp);
  const auto d = s.add_shape(Disc(0.5), 1.0);
  // A pair that has just touched, drifting in +x across x = 20 while
  // sheared along x; particle 0 wraps about 0.015 s before particle 1, well
  // inside the ~0.06 s contact.
  s.add_particle(d, Pose(19.97, 5.0, 0), Vec2(2.05, 0.05));
  s.add_particle(d, Pose(19.90, 5.99, 0), Vec2(1.95, -0.05));
  double prev_spring = 0.0;
  int split_steps = 0;
  for (int k = 0; k < 2000; ++k) {
    s.step();
    const auto& pr = s.pair_list().pairs();
    BOOST_REQUIRE(pr.size() == 1u);
    if (!pr[0].in_contact) break;
    if (s.particles().image_x[0] + s.particles().image_x[1] == 1) {  // one wrapped, the other not yet
      ++split_steps;
      BOOST_TEST(std::abs(pr[0].spring) > 0.0);
      // Sticking: it grew by v_t dt (|v_t| <= 0.11 m/s), no reset. (At the
      // end of the contact the cap mu F_N shrinks and the spring slips.)
      if (s.contact_stats().sliding == 0) BOOST_TEST(std::abs(pr[0].spring - prev_spring) < 0.11 * sp.dt * 1.01);
    }
    prev_spring = pr[0].spring;
  }
  BOOST_TEST(split_steps > 50);
}

BOOST_AUTO_TEST_CASE(wall_restitution_matches_closed_form) {
  // A disc (linear law) and a rectangle face-on (area law: stiffness k_n L)
  // bouncing off a wall: the wall is infinitely heavy, so m_eff = m.
  struct Case { Shape shape; bool area; double stiffness_per_unit; double length; };
  for (int c = 0; c < 2; ++c) {
    SystemParams sp;
    sp.box = Box::walls(20.0, 20.0);
    const double gamma = 30.0;
    double k, m;
    System s = [&] {
      if (c == 0) {
        LinearDepthLaw::Params lp;
        lp.k_n = 2e3;
        lp.gamma_n = gamma;
        sp.contact.normal = lp;
      } else {
        AreaLaw::Params ap;
        ap.k_n = 4e2;
        ap.gamma_n = gamma;
        sp.contact.normal = ap;
      }
      return System(sp);
    }();
    const auto shape = c == 0 ? s.add_shape(Disc(0.5), 1.0) : s.add_shape(paper_rectangle(5.0), 0.1);
    m = s.shape(shape).area() * (c == 0 ? 1.0 : 0.1);
    k = c == 0 ? 2e3 : 4e2 * 5.0;
    const double tc = M_PI / std::sqrt(k / m - gamma * gamma / 4);
    SystemParams fixed = s.params();
    fixed.dt = tc / 2000;
    System t(fixed);
    t.add_shape(s.shape(shape), c == 0 ? 1.0 : 0.1);
    t.add_particle(0, Pose(10.0, 0.5 + 1e-3, 0), Vec2(0.0, -0.5));  // falls onto the floor y = 0
    t.run(static_cast<std::uint64_t>(3 * tc / fixed.dt));
    const double e = t.particles().vy[0] / 0.5;
    BOOST_TEST_MESSAGE("wall case " << c << ": e = " << e << ", closed form " << std::exp(-gamma * tc / 2));
    BOOST_TEST(std::abs(e / std::exp(-gamma * tc / 2) - 1.0) < 2e-3);
    BOOST_TEST(std::abs(t.particles().vx[0]) < 1e-12);
    BOOST_TEST(std::abs(t.particles().omega[0]) < 1e-9);  // face-on and central: no spin
  }
}

// The overlap guard watches walls as it watches pairs (the wall contacts
// once had their own copy of the force code, which skipped it: a disc
// driven into a wall at 5 m/s with k_n = 10 N/m reached a depth of 1.58
// times its size without a word). Each stepping stops at the step where the
// depth first passes the limit, with the wall named, and the pair of discs
// in the same impact stops the same way.
BOOST_AUTO_TEST_CASE(the_overlap_guard_stops_a_disc_driven_into_a_wall) {
  for (const Stepping stepping : {Stepping::brute_force, Stepping::activity}) {
    for (const bool wall : {true, false}) {
      SystemParams sp;
      sp.box = Box::walls(20.0, 20.0);
      sp.stepping = stepping;
      LinearDepthLaw::Params lp;
      lp.k_n = 10.0;
      sp.contact.normal = lp;
      sp.dt = 1e-3;
      System s(sp);
      s.add_shape(Disc(0.5), 1.0);
      if (wall) {
        s.add_particle(0, Pose(10.0, 0.6, 0), Vec2(0.0, -5.0));  // towards the floor y = 0
      } else {
        s.add_particle(0, Pose(8.9, 10.0, 0), Vec2(2.5, 0.0));  // head on, the same closing speed
        s.add_particle(0, Pose(11.1, 10.0, 0), Vec2(-2.5, 0.0));
      }
      BOOST_TEST_CONTEXT(to_string(stepping) << (wall ? ", wall" : ", pair")) {
        bool stopped = false;
        double depth_before = 0.0;
        try {
          for (int k = 0; k < 2000; ++k) {
            depth_before = s.contact_stats().max_depth_ratio;
            s.step();
          }
        } catch (const SimulationError& e) {
          stopped = true;
          const std::string m = e.what();
          BOOST_TEST_MESSAGE(m);
          BOOST_TEST((m.find(wall ? "and a wall reached" : "and 1 reached") != std::string::npos));
          BOOST_TEST(s.contact_stats().max_depth_ratio > sp.guards.max_overlap_fraction);
          BOOST_TEST(depth_before <= sp.guards.max_overlap_fraction);  // the first step past the limit
        }
        BOOST_TEST(stopped);
      }
    }
  }
}

BOOST_AUTO_TEST_CASE(walls_confine_an_elastic_gas_without_adding_energy) {
  // Elastic discs (a law with a potential) in a walled box: kinetic plus
  // stored elastic energy is conserved to the integrator's accuracy, and no
  // particle leaves the box.
  SystemParams sp;
  sp.box = Box::walls(30.0, 30.0);
  LinearDepthLaw::Params lp;
  lp.k_n = 2e3;
  sp.contact.normal = lp;
  sp.dt = 5e-5;
  sp.guards.interval = 100;
  sp.guards.max_overlap_fraction = 0.5;  // soft springs and fast discs: deep but legitimate overlaps
  System s(sp);
  const auto d = s.add_shape(Disc(0.5), 1.0);
  const auto b = s.add_shape(Disc(0.8), 1.0);
  GasParams gp;
  gp.seed = 3;
  gp.velocity_sigma = 3.0;
  std::vector<std::uint32_t> shapes;
  for (int k = 0; k < 60; ++k) shapes.push_back(k % 2 ? d : b);
  add_random_gas(s, shapes, gp);
  const double e0 = s.translational_energy() + s.rotational_energy();
  std::size_t wall_hits = 0;
  for (int k = 0; k < 80000; ++k) {  // 4 s: every particle meets the walls many times
    s.step();
    wall_hits += s.contact_stats().contacts;
  }
  const double e = s.translational_energy() + s.rotational_energy() + s.contact_stats().elastic_energy;
  BOOST_TEST_MESSAGE("walled elastic disc gas: relative energy change " << e / e0 - 1);
  BOOST_TEST(wall_hits > 10000u);
  BOOST_TEST(std::abs(e / e0 - 1) < 1e-4);
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    BOOST_TEST(s.particles().x[i] > 0.0);
    BOOST_TEST(s.particles().x[i] < 30.0);
    BOOST_TEST(s.particles().y[i] > 0.0);
    BOOST_TEST(s.particles().y[i] < 30.0);
  }
}

BOOST_AUTO_TEST_CASE(area_law_elastic_collisions_are_not_conservative) {
  // A property of the paper's model, pinned down so that nobody mistakes it
  // for an integration error: for oblique elastic collisions of rectangles
  // the energy change converges in dt to a non-zero value.
  auto change = [](double dt) {
    SystemParams sp;
    AreaLaw::Params ap;
    ap.k_n = 4e3;
    sp.contact.normal = ap;
    sp.dt = dt;
    System s(sp);
    const auto r = s.add_shape(paper_rectangle(3.0), 0.4);
    s.add_particle(r, Pose(0, 0, 0.7), Vec2(1.0, 0), 0.4);
    s.add_particle(r, Pose(4.0, 0.6, -1.1), Vec2(-1.0, 0), 0.0);
    const double e0 = s.translational_energy() + s.rotational_energy();
    bool touched = false;
    for (int k = 0; k < static_cast<int>(4.0 / dt); ++k) {
      s.step();
      if (s.contact_stats().contacts) touched = true;
      else if (touched) break;
    }
    BOOST_TEST(touched);
    return (s.translational_energy() + s.rotational_energy()) / e0 - 1;
  };
  const double coarse = change(1e-4), fine = change(1.25e-5);
  BOOST_TEST_MESSAGE("elastic rectangle collision: dE/E = " << coarse << " (dt 1e-4), " << fine << " (dt 1.25e-5)");
  BOOST_TEST(std::abs(fine) > 1e-4);                    // not conserved ...
  BOOST_TEST(std::abs(coarse - fine) < 1e-3 * std::abs(fine));  // ... and not a dt effect
}

BOOST_AUTO_TEST_CASE(unstable_dt_is_refused_with_the_limit) {
  SystemParams sp;
  LinearDepthLaw::Params lp;
  lp.k_n = 1e6;
  sp.contact.normal = lp;
  sp.dt = 1e-2;
  System s(sp);
  const auto d = s.add_shape(Disc(0.5), 1.0);
  s.add_particle(d, Pose(0, 0, 0));
  try {
    s.step();
    BOOST_FAIL("an unstable dt was accepted");
  } catch (const InvalidArgument& e) {
    const std::string m = e.what();
    BOOST_TEST(m.find("exceeds the stability limit") != std::string::npos);
    BOOST_TEST(m.find("linear spring-dashpot") != std::string::npos);
  }
}

BOOST_AUTO_TEST_CASE(a_blown_up_run_stops_with_a_diagnosis) {
  // dt far beyond the limit, forced through: the guards must stop the run
  // with a message naming the cause, never let NaN through silently.
  SystemParams sp;
  LinearDepthLaw::Params lp;
  lp.k_n = 1e6;
  sp.contact.normal = lp;
  sp.dt = 2e-2;
  sp.allow_unstable_dt = true;
  sp.guards.interval = 1;
  System s(sp);
  const auto d = s.add_shape(Disc(0.5), 1.0);
  s.add_particle(d, Pose(0, 0, 0), Vec2(1, 0));
  s.add_particle(d, Pose(1.1, 0, 0), Vec2(-1, 0));
  bool stopped = false;
  try {
    s.run(2000);
  } catch (const SimulationError& e) {
    stopped = true;
    const std::string m = e.what();
    BOOST_TEST((m.find("energy grew") != std::string::npos || m.find("non-finite") != std::string::npos));
    BOOST_TEST(m.find("dt") != std::string::npos);
  }
  BOOST_TEST(stopped);
}

BOOST_AUTO_TEST_CASE(damping_beyond_gears_limit_is_named) {
  // Two discs captured by a damping whose rate x dt (0.3) is past Gear
  // PC5's limit (about 0.16) while the stiffness is well resolved: the run
  // must stop, and the message must point at the damping with a dt to try.
  // The same pair at gamma_N dt = 0.03 runs without a word.
  auto pair = [](double gamma, IntegratorKind scheme = IntegratorKind::gear_pc5) {
    SystemParams sp;
    sp.integrator = scheme;
    LinearDepthLaw::Params lp;
    lp.k_n = 10.0;
    lp.gamma_n = gamma;
    sp.contact.normal = lp;
    sp.dt = 1e-3;
    sp.guards.interval = 10;
    System s(sp);
    const auto d = s.add_shape(Disc(0.5), 1.0);
    s.add_particle(d, Pose(0, 0, 0), Vec2(0.2, 0));
    s.add_particle(d, Pose(1.05, 0, 0), Vec2(-0.2, 0));
    return s;
  };
  System bad = pair(300.0);
  std::string what;
  try {
    bad.run(20000);
  } catch (const SimulationError& e) {
    what = e.what();
  }
  BOOST_TEST(what.find("damping this strong") != std::string::npos, what);
  BOOST_TEST(what.find("0.018 / gamma_N = 6e-05 s") != std::string::npos, what);
  System good = pair(30.0);
  BOOST_CHECK_NO_THROW(good.run(20000));
  // Velocity Verlet is stable on a damped mode to lambda dt = 1: the pair
  // that stopped Gear runs, and ends apart and slower than it came.
  System verlet = pair(300.0, IntegratorKind::velocity_verlet);
  BOOST_CHECK_NO_THROW(verlet.run(20000));
  BOOST_TEST(std::isfinite(verlet.translational_energy()));
  BOOST_TEST(verlet.translational_energy() < 0.04 * 0.5 * 2.0);
}

BOOST_AUTO_TEST_CASE(lever_arms_raise_a_contacts_damping_rate) {
  // The damping force is m_eff gamma_N v_n with m_eff the pair's reduced
  // mass, but it acts at the contact point, whose normal velocity responds
  // to it through 1/m + (r x n)^2 / I per body: a contact at distance a from
  // each centre along two parallel 1 x d rectangles, normal across them,
  // damps at lambda = f gamma_N with f = 1 + m a^2 / I = 1 + 12 a^2 / (d^2 +
  // 1) (equal masses, I = m (d^2 + 1) / 12 with d in metres). Gear PC5 is
  // stable on a damped mode to lambda dt = step_rule(gear).damped_limit, so
  // such a pair, side by side and overlapping by 0.1 m at their ends, must
  // turn unstable just past dt* = damped_limit / (f gamma_N) and keep its
  // energy just below it, while one contact's own rate gamma_N is still 2-3.5
  // times below Gear's limit there. (This is why the paper's rods stop Gear
  // at t_c/25 in a dilute gas while a pair of squares is stable to t_c/18:
  // docs/TIME_STEP.md.)
  const double gamma = paper::strong_gamma, ell = 0.1;
  const double limit = step_rule(IntegratorKind::gear_pc5).damped_limit;
  enum Guards { none, all, overlap_only };
  auto pair = [&](double d, double dt, IntegratorKind scheme, Guards guards, double speed, double side) {
    SystemParams sp;
    sp.integrator = scheme;
    sp.contact = paper::contact_model(gamma);
    sp.box = Box::periodic(100.0, 100.0);
    sp.dt = dt;
    if (guards != all) sp.guards.interval = 0;
    if (guards == none) sp.guards.max_overlap_fraction = 0.0;
    System s(sp);
    const auto r = s.add_shape(paper_rectangle(d), paper::areal_density());
    s.add_particle(r, Pose(50.0, 50.0, 0.0));
    s.add_particle(r, Pose(50.0 + d - side, 51.0, 0.0), Vec2(0.0, -speed));  // long sides touching, ends overlapping by `side`
    return s;
  };
  auto energy_after = [&](double d, double dt, IntegratorKind scheme) {
    System s = pair(d, dt, scheme, none, 0.05, ell);
    const double e0 = s.translational_energy() + s.rotational_energy();
    s.run(static_cast<std::uint64_t>(std::lround(0.05 / dt)));  // the pair stays glued: a lasting contact
    return (s.translational_energy() + s.rotational_energy()) / e0;
  };
  auto lever = [&](double d) { return 1.0 + 3.0 * (d - ell) * (d - ell) / (d * d + 1.0); };  // f at a = (d - ell) / 2
  for (const double d : {1.0, 2.0, 5.0}) {
    const double f = lever(d), critical = limit / (f * gamma);
    const double reference = energy_after(d, critical / 20.0, IntegratorKind::velocity_verlet);
    BOOST_TEST(reference < 0.9);  // a dissipative collision
    const double below = energy_after(d, 0.9 * critical, IntegratorKind::gear_pc5);
    BOOST_TEST(std::abs(below - reference) < 0.015, "d = " << d << " (f = " << f << "), Gear at 0.9 dt*: " << below << " against " << reference);
    const double above = energy_after(d, 1.15 * critical, IntegratorKind::gear_pc5);
    BOOST_TEST(above > 1.0, "d = " << d << " (f = " << f << "), Gear at 1.15 dt*: energy ratio " << above << " should grow");
    const double verlet = energy_after(d, 1.15 * critical, IntegratorKind::velocity_verlet);
    BOOST_TEST(std::abs(verlet - reference) < 0.015, "d = " << d << ", Verlet at 1.15 dt*: " << verlet << " against " << reference);
  }
  // With the guards on, the run stops and the message names the damping
  // and the rectangles' largest lever factor, 1 + m r^2 / I = 4: the
  // energy guard's here, and the overlap guard's for a face-on impact too
  // fast for k_n (2000 m/s at the advised step, gamma_N dt = 0.024), where
  // the damping is a possible cause as well.
  for (const Guards g : {all, overlap_only}) {
    System guarded = g == all ? pair(5.0, 1.15 * limit / (lever(5.0) * gamma), IntegratorKind::gear_pc5, g, 0.05, ell)
                              : pair(5.0, 1e-6, IntegratorKind::gear_pc5, g, 2000.0, 5.0);  // face-on
    if (g == overlap_only) guarded.set_dt(guarded.step_advice().recommended_dt);
    std::string what;
    try {
      guarded.run(static_cast<std::uint64_t>(std::lround(0.2 / guarded.params().dt)));
    } catch (const SimulationError& e) {
      what = e.what();
    }
    BOOST_TEST(what.find(g == all ? "kinetic energy grew" : "the overlap of particles") == 0u, what);
    BOOST_TEST(what.find("damping this strong") != std::string::npos, what);
    BOOST_TEST(what.find("up to 4 times (lever arms)") != std::string::npos, what);
  }
}

BOOST_AUTO_TEST_CASE(dissipative_gas_never_trips_the_energy_guard) {
  System s = mixed_gas(Box::periodic(32.0, 22.0), IntegratorKind::gear_pc5, true, 8);
  const double e0 = s.translational_energy() + s.rotational_energy();
  BOOST_CHECK_NO_THROW(s.run(4000));
  BOOST_TEST(s.translational_energy() + s.rotational_energy() < e0);
}

namespace {

// A soft, fast, frictional gas of rectangles and discs that collides a lot.
// reorder_every = 0 keeps slots fixed; > 0 reorders every so many builds
// (this small system is reordered only because the minimum is lowered).
System busy_gas(int threads, int reorder_every, IntegratorKind integrator = IntegratorKind::gear_pc5,
               bool walls = false, const std::function<void(SystemParams&)>& tweak = {}) {
  SystemParams sp;
  sp.integrator = integrator;
  sp.box = walls ? Box::walls(40.0, 40.0) : Box::periodic(40.0, 40.0);
  AreaLaw::Params ap;
  ap.gamma_n = 20.0;
  sp.contact.normal = ap;
  sp.contact.tangential = CundallStrack::Params{40.0, 20.0 / 3.0, 0.25};
  sp.dt = 1e-4;
  sp.threads.count = threads;
  sp.neighbours.skin = 0.3;
  sp.neighbours.reorder_every = reorder_every;
  sp.neighbours.reorder_min_particles = 0;
  sp.guards.max_overlap_fraction = 0.5;  // deep but legitimate overlaps
  sp.threads.min_particles = 0;      // a team even for these 150 particles
  sp.threads.probe_every = 0;        // and for all their steps (a team of 150 is slower than one thread)
  if (tweak) tweak(sp);
  System s(sp);
  std::vector<std::uint32_t> shapes;
  const auto r = s.add_shape(paper_rectangle(3.0), 0.5), d = s.add_shape(Disc(0.7), 0.5);
  for (int k = 0; k < 150; ++k) shapes.push_back(k % 3 ? r : d);
  GasParams gp;
  gp.seed = 11;
  gp.velocity_sigma = 2.0;
  gp.angular_velocity_sigma = 1.0;
  add_random_gas(s, shapes, gp);
  return s;
}

// Positions, angles and velocities in the order of the particles' ids.
std::vector<double> state_by_id(const System& s) {
  std::vector<double> out;
  const Particles& p = s.particles();
  for (const auto* v : {&p.x, &p.y, &p.angle, &p.vx, &p.vy, &p.omega})
    for (std::uint32_t id = 0; id < p.size(); ++id) out.push_back((*v)[s.index_of(id)]);
  return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(thread_count_does_not_change_a_single_bit) {
  // Each thread sums the forces of the particles it integrates, in the
  // order of the pair list; the first thread adds up the statistics. Both
  // must come out as one thread's, in periodic and in walled boxes (whose
  // contacts one thread still adds).
  for (const bool walls : {false, true})
    for (const IntegratorKind kind :
         {IntegratorKind::gear_pc5, IntegratorKind::velocity_verlet, IntegratorKind::semi_implicit_euler}) {
      if (walls && kind != IntegratorKind::gear_pc5) continue;  // the walls' path does not depend on the scheme
      BOOST_TEST_CONTEXT(to_string(kind) << (walls ? ", walls" : ", periodic")) {
        auto final_state = [kind, walls](int threads) {
          System s = busy_gas(threads, 3, kind, walls);
          std::size_t contacts = 0, sliding = 0;
          std::vector<double> stats;
          for (int k = 0; k < 3000; ++k) {
            s.step();
            const ContactStats& c = s.contact_stats();
            contacts += c.contacts;
            sliding += c.sliding;
            stats.insert(stats.end(), {double(c.contacts), double(c.started), double(c.sliding), c.max_depth_ratio,
                                       c.elastic_bound, double(c.candidates), double(s.collisions())});
          }
          BOOST_TEST(contacts > 1000u);
          BOOST_TEST(sliding > 10u);
          std::vector<double> out = state_by_id(s);
          out.insert(out.end(), stats.begin(), stats.end());
          return out;
        };
        const auto one = final_state(1), two = final_state(2), three = final_state(3);
        BOOST_TEST(one == two);  // exact equality of every double, the statistics of every step too
        BOOST_TEST(one == three);
        // run(n) keeps a team for many steps (one parallel region until the
        // energy check or a reorder is due): the same bits as step() by step().
        const std::vector<double> state(one.begin(), one.begin() + 900);  // by id, as step() left it
        const double collisions = one.back();
        System runs = busy_gas(2, 3, kind, walls);
        for (const std::uint64_t n : {1u, 2u, 997u, 1000u, 999u, 1u}) runs.run(n);
        BOOST_TEST(state_by_id(runs) == state);
        BOOST_TEST(double(runs.collisions()) == collisions);
        BOOST_TEST(runs.steps() == 3000u);
        BOOST_TEST(runs.team_use().team == 3000u);
        // The team and one thread taking turns, in windows of 7 steps (as
        // TeamChoice does when they are about as fast): the same bits.
        System turns = busy_gas(2, 3, kind, walls, [](SystemParams& sp) {
          sp.threads.probe_every = 1;
          sp.threads.window = 7;
        });
        turns.run(3000);
        BOOST_TEST(state_by_id(turns) == state);
        BOOST_TEST(double(turns.collisions()) == collisions);
        BOOST_TEST(turns.team_use().team > 1000u);
        BOOST_TEST(turns.team_use().one_thread > 1000u);
        BOOST_TEST(turns.steps() == 3000u);
        BOOST_TEST(turns.time() == runs.time());
        if (kind == IntegratorKind::gear_pc5) {  // the shares do not depend on the scheme
          // The threads' shares follow their timings (three threads on two
          // cores are never equally fast) and change no bit.
          System skewed = busy_gas(3, 3, kind, walls, [](SystemParams& sp) { sp.threads.balance_every = 1; });
          skewed.run(3000);
          // Periodic: each thread takes its own particles' pairs, and the
          // particle share moves; walled: both shares move on their own.
          std::vector<std::vector<double>> moving{skewed.particle_shares()};
          if (walls) moving.push_back(skewed.pair_shares());
          for (const auto& shares : moving) {
            BOOST_TEST(shares.size() == 3u);
            double moved = 0.0;  // from equal shares (which differ from each other by round-off only)
            for (const double x : shares) moved = std::max(moved, std::abs(x - 1.0 / 3.0));
            BOOST_TEST(moved > 1e-3);
          }
          if (!walls) {
            const auto pairs = skewed.pair_shares();  // not used: left equal
            for (const double x : pairs) BOOST_TEST(std::abs(x - 1.0 / 3.0) < 1e-12);
          }
          BOOST_TEST(state_by_id(skewed) == state);
          BOOST_TEST(double(skewed.collisions()) == collisions);
        }
      }
    }
}

BOOST_AUTO_TEST_CASE(pairs_passed_over_are_apart) {
  // The force pass passes over a pair while its certificate holds (the gap
  // found at an earlier pass exceeds how far the two bodies can have moved
  // since, rotation included). Then it must be apart, as the narrow phase
  // would find: after every step, every listed pair's contact flag equals
  // the narrow phase at the present poses (velocity Verlet evaluates the
  // forces at the positions a step ends with). Fast spins and slow centres
  // make the rotation's share of the bound the one that matters; reordering
  // and a save and load in the middle move the bounds' origins.
  for (const int threads : {1, 2}) {
    BOOST_TEST_CONTEXT(threads << " thread(s)") {
      System s = busy_gas(threads, 3, IntegratorKind::velocity_verlet, false, [](SystemParams& sp) { sp.neighbours.skin = 1.0; });
      for (std::size_t i = 0; i < s.particles().size(); ++i)  // spin fast, move slowly
        s.set_velocity(i, 0.1 * Vec2(s.particles().vx[i], s.particles().vy[i]), 15.0 * s.particles().omega[i]);
      std::size_t touching = 0, certified = 0, wrong = 0;
      for (int k = 0; k < 3000; ++k) {
        s.step();
        if (k == 1500) {  // a checkpoint's round trip: certificates are not saved
          std::stringstream buf;
          s.save_state(buf);
          s.load_state(buf);
        }
        const Particles& p = s.particles();
        const Box& box = s.params().box;
        for (const CandidatePair& c : s.pair_list().pairs()) {
          const Transform xi(Vec2(p.x[c.i], p.y[c.i]), Rot::from_angle(p.angle[c.i]));
          const Vec2 d = box.minimum_image(Vec2(p.x[c.j] - p.x[c.i], p.y[c.j] - p.y[c.i]));
          const Transform xj(xi.position + d, Rot::from_angle(p.angle[c.j]));
          const bool now = collide(s.shape(p.shape[c.i]), xi, s.shape(p.shape[c.j]), xj, s.params().tolerances, true).touching;
          wrong += now != c.in_contact;
          touching += now;
          certified += c.apart > 0.0;
        }
      }
      BOOST_TEST(wrong == 0u);
      BOOST_TEST(touching > 3000u);     // contacts in plenty (pair-steps)
      BOOST_TEST(certified > 100000u);  // and pairs passed over in plenty
    }
  }
}

BOOST_AUTO_TEST_CASE(a_team_stops_at_the_step_where_a_guard_trips) {
  // Inside run()'s parallel region the every-step guards (finite state,
  // overlap depth) are checked by the team: a run must stop at the same
  // step, with the same message, on any thread count.
  auto stop = [](int threads, bool blow_up) {
    // No reordering: a region would also end at the reorders that a list
    // rebuilt at every step (NaN positions) brings, and hide a guard that
    // never trips inside it.
    System s = busy_gas(threads, 0, IntegratorKind::gear_pc5, false, [blow_up](SystemParams& sp) {
      sp.guards.interval = 0;  // only the every-step guards
      if (blow_up) {          // a time step far beyond the limit: the state goes non-finite
        sp.dt = 0.3;
        sp.allow_unstable_dt = true;
        sp.guards.max_overlap_fraction = 0.0;
      } else {
        sp.guards.max_overlap_fraction = 0.1;
      }
    });
    std::string what;
    try {
      s.run(3000);
    } catch (const SimulationError& e) {
      what = e.what();
    }
    return std::make_pair(what, s.steps());
  };
  for (const bool blow_up : {false, true}) {
    BOOST_TEST_CONTEXT((blow_up ? "non-finite state" : "overlap depth")) {
      const auto one = stop(1, blow_up);
      BOOST_TEST(one.first.find(blow_up ? "non-finite" : "overlap") != std::string::npos);
      BOOST_TEST(one.second < 3000u);
      BOOST_TEST(one.second > 1u);
      const auto two = stop(2, blow_up), three = stop(3, blow_up);
      BOOST_TEST(two.first == one.first);
      BOOST_TEST(two.second == one.second);
      BOOST_TEST(three.first == one.first);
      BOOST_TEST(three.second == one.second);
    }
  }
}

BOOST_AUTO_TEST_CASE(reordering_changes_slots_not_physics) {
  // Reordering changes the order of the force sums, so the runs agree to
  // round-off (amplified by the collisions), not bit for bit. A spring lost
  // or misassigned at a reorder would show as a difference of order
  // k_t xi dt / m, far above that.
  System fixed = busy_gas(1, 0), moving = busy_gas(1, 1);
  std::size_t contacts = 0;
  bool slots_moved = false;
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    fixed.step();
    moving.step();
    contacts += moving.contact_stats().contacts;
    for (std::uint32_t id = 0; id < 150; ++id) slots_moved |= moving.index_of(id) != id;
    if (k % 100 == 99) {
      const auto a = state_by_id(fixed), b = state_by_id(moving);
      for (std::size_t m = 0; m < a.size(); ++m) worst = std::max(worst, std::abs(a[m] - b[m]));
    }
  }
  BOOST_TEST(slots_moved);
  BOOST_TEST(contacts > 1000u);
  BOOST_TEST(worst < 1e-9);
  BOOST_TEST_MESSAGE("largest difference by id: " << worst);
  // Every id has exactly one slot, and the slot holds that id.
  for (std::uint32_t id = 0; id < 150; ++id) BOOST_TEST(moving.particles().id[moving.index_of(id)] == id);
  BOOST_CHECK_THROW(moving.index_of(150), InvalidArgument);
  const double e = fixed.translational_energy() + fixed.rotational_energy();
  BOOST_TEST(std::abs(moving.translational_energy() + moving.rotational_energy() - e) < 1e-9 * e);
}

BOOST_AUTO_TEST_CASE(reordering_copes_with_particles_far_apart) {
  // Two escapees a million metres out along both axes of an open box would
  // ask the reorder for 65536^2 cells; it uses coarser ones instead.
  SystemParams sp;
  sp.neighbours.reorder_min_particles = 0;
  System s(sp);
  const auto d = s.add_shape(Disc(0.5), 1.0);
  for (int k = 0; k < 20; ++k) s.add_particle(d, Pose(3.0 * (k % 5), 3.0 * (k / 5), 0.0));
  s.add_particle(d, Pose(1e6, 1e6, 0.0));
  s.add_particle(d, Pose(-1e6, -1e6, 0.0));
  BOOST_CHECK_NO_THROW(s.reorder());
  for (std::uint32_t id = 0; id < 22; ++id) BOOST_TEST(s.particles().id[s.index_of(id)] == id);
  BOOST_TEST(s.particles().x[s.index_of(20)] == 1e6);
}

BOOST_AUTO_TEST_CASE(a_restored_state_continues_bit_identically) {
  for (const int threads : {1, 2}) {
    System a = busy_gas(threads, 3);
    a.run(1500);
    std::stringstream saved;
    a.save_state(saved);
    a.run(1500);
    System b = busy_gas(threads, 3);  // same scene, fresh start
    b.load_state(saved);
    BOOST_TEST(b.time() == 1500 * 1e-4, boost::test_tools::tolerance(1e-12));
    b.run(1500);
    BOOST_TEST(state_by_id(a) == state_by_id(b));  // every bit
    BOOST_TEST(a.collisions() == b.collisions());
    BOOST_TEST(a.collisions() > 20u);
  }
  // Data that does not fit is refused with a reason, never half-applied silently.
  System a = busy_gas(1, 3);
  a.run(10);
  std::stringstream saved;
  a.save_state(saved);
  const std::string bytes = saved.str();
  SystemParams sp;
  sp.box = Box::periodic(40.0, 40.0);
  System other(sp);
  other.add_particle(other.add_shape(Disc(1.0), 1.0), Pose(1, 1, 0));
  std::stringstream s1(bytes);
  BOOST_CHECK_THROW(other.load_state(s1), InvalidArgument);
  System c = busy_gas(1, 3);
  std::stringstream truncated(bytes.substr(0, bytes.size() / 2));
  BOOST_CHECK_THROW(c.load_state(truncated), InvalidArgument);
  std::stringstream garbage(std::string(bytes.size(), 'x'));
  BOOST_CHECK_THROW(c.load_state(garbage), InvalidArgument);
}

BOOST_AUTO_TEST_CASE(collisions_are_counted_once_per_contact) {
  SystemParams sp;
  LinearDepthLaw::Params lp;
  lp.k_n = 1e4;
  lp.gamma_n = 5.0;
  sp.contact.normal = lp;
  sp.dt = 1e-4;
  System s(sp);
  const auto d = s.add_shape(Disc(0.5), 1.0);
  s.add_particle(d, Pose(0, 0, 0), Vec2(1, 0));
  s.add_particle(d, Pose(1.5, 0, 0), Vec2(-1, 0));
  s.add_particle(d, Pose(0, 5, 0), Vec2(0, 0));
  s.run(20000);
  BOOST_TEST(s.collisions() == 1u);
}

// The area law is not conservative: a rectangle spinning at 100 rad/s that
// lands on another gains a few percent of energy even at gamma_N = 100 1/s
// (docs/MODEL.md, Findings). The guard must let that pass with the area law's own
// tolerance and stop it when that tolerance is set to zero.
BOOST_AUTO_TEST_CASE(area_law_energy_gain_passes_its_own_guard) {
  auto spin_impact = [](double area_tolerance) {
    ImpactSetup s;
    AreaLaw::Params a;
    a.gamma_n = 100.0;
    s.params.contact.normal = a;
    s.params.guards.interval = 100;
    s.params.guards.energy_tolerance = 0.0;  // not the area law's: must not matter here
    s.params.guards.energy_tolerance_area = area_tolerance;
    s.params.dt = 2e-5;
    s.shape_a = paper_rectangle(5.0);
    s.shape_b = paper_rectangle(5.0);
    s.density = paper::areal_density();
    const double top = support_point(s.shape_a, Rot::from_angle(0.0), Vec2(0, 1)).y();
    const double bottom = support_point(s.shape_b, Rot::from_angle(0.0), Vec2(0, -1)).y();
    s.pose_a = Pose(0, 0, 0);
    s.pose_b = Pose(0, top - bottom + 1e-4, 0);
    s.velocity_a = Vec2(0, 0.5);
    s.velocity_b = Vec2(0, -0.5);
    s.omega_b = 100.0;
    s.time_limit = 0.2;
    return simulate_impact(s);
  };
  const ImpactResult loose = spin_impact(0.05);
  BOOST_TEST(std::string(to_string(loose.outcome)) == "rebound");
  BOOST_TEST(loose.energy_ratio > 1.0);  // the gain is real
  const ImpactResult tight = spin_impact(0.0);
  BOOST_TEST(std::string(to_string(tight.outcome)) == "stopped");
  BOOST_TEST(tight.diagnostic.find("kinetic energy grew") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(bad_arguments_are_refused) {
  SystemParams sp;
  sp.dt = -1.0;
  BOOST_CHECK_THROW(System{sp}, InvalidArgument);
  sp.dt = 1e-4;
  AreaLaw::Params ap;
  ap.gamma_n = -1.0;
  sp.contact.normal = ap;
  BOOST_CHECK_THROW(System{sp}, InvalidArgument);
  sp.contact.normal = AreaLaw::Params{};
  sp.guards.energy_tolerance_area = -0.01;
  BOOST_CHECK_THROW(System{sp}, InvalidArgument);
  sp.guards.energy_tolerance_area = NAN;
  BOOST_CHECK_THROW(System{sp}, InvalidArgument);
  sp.guards.energy_tolerance_area = 0.05;
  System s(sp);
  BOOST_CHECK_THROW(s.add_shape(Disc(1.0), 0.0), InvalidArgument);
  BOOST_CHECK_THROW(s.add_particle(3, Pose(0, 0, 0)), InvalidArgument);
  const auto d = s.add_shape(Disc(1.0), 1.0);
  BOOST_CHECK_THROW(s.add_particle(d, Pose(NAN, 0, 0)), InvalidArgument);
  // A periodic box too small for the minimum image.
  SystemParams small;
  small.box = Box::periodic(3.0, 3.0);
  System t(small);
  const auto r = t.add_shape(paper_rectangle(2.0), 1.0);
  t.add_particle(r, Pose(1, 1, 0));
  BOOST_CHECK_THROW(t.step(), InvalidArgument);
}

BOOST_AUTO_TEST_SUITE_END()
