// Activity-aware stepping against brute force: the same physics where free
// flight is exact (round-off apart), no contact onset missed, checkpoints,
// walls, and the clock passing over empty stretches.
#include "polydem/core/error.hpp"
#include "polydem/geometry/shapes.hpp"
#include "polydem/geometry/voronoi.hpp"
#include "polydem/simulation/initial_state.hpp"
#include "polydem/simulation/system.hpp"

#include <boost/test/unit_test.hpp>

#include <string>
#include <utility>
#include <vector>

#include <cmath>
#include <sstream>

using namespace polydem;

namespace {

struct GasSpec {
  int n = 120;
  double phi = 0.07;
  bool friction = true, rotation = true, walls = false, mixed = false;
  IntegratorKind integrator = IntegratorKind::gear_pc5;
  double gamma_n = 1e3;
  std::uint64_t seed = 3;
  int threads = 1;
  std::size_t min_awake = 256;
  int probe_every = 0;  // 0: the team takes every step it may (1: it alternates with one thread)
  int window = 256;
  int balance_every = 64;  // the team's shares follow its threads' timings every this many team steps
  bool reorder = false;  // slots in cell order at every list build (this gas is too small for the default)
  double skin = 0.0;  // activity-aware list skin [m]; 0: the default (the largest bounding diameter)
  double dt = 0.0;  // [s]; 0: t_c / 50; otherwise a step beyond any limit, with only the every-step guards
};

// Rectangles 1 x 5 (or a mixture with discs and Voronoi cells) with the area
// law, t_c about 1e-3 s and dt = t_c / 50, as the paper's gas.
System gas(const GasSpec& g, Stepping stepping) {
  SystemParams sp;
  AreaLaw::Params law;
  law.k_n = 4e2;
  law.gamma_n = g.gamma_n;
  sp.contact.normal = law;
  const double tc = 1e-3, omega0 = M_PI / tc, rho = 2.0 * law.k_n / (omega0 * omega0);
  if (g.friction) sp.contact.tangential = CundallStrack::Params{40.0, g.gamma_n / 3.0, 0.25};
  sp.rotation = g.rotation;
  sp.integrator = g.integrator;
  sp.dt = tc / 50.0;
  sp.neighbours.skin = 0.5;
  sp.stepping = stepping;
  sp.threads.count = g.threads;
  sp.threads.min_awake = g.min_awake;
  sp.threads.probe_every = g.probe_every;
  sp.threads.window = g.window;
  sp.threads.balance_every = g.balance_every;
  sp.activity.skin = g.skin;
  if (g.reorder) {
    sp.neighbours.reorder_every = 1;
    sp.neighbours.reorder_min_particles = 0;
  }
  sp.allow_unstable_dt = true;  // vertex contacts of the mixture
  if (g.dt > 0.0) {
    sp.dt = g.dt;
    sp.guards.max_overlap_fraction = 0.0;
    sp.guards.interval = 0;
  }
  std::vector<ConvexPolygon> kinds{paper_rectangle(5.0)};
  if (g.mixed) {
    VoronoiParams vp;
    vp.seed = 5;
    kinds.push_back(voronoi_polygons(vp)[2]);
    kinds.push_back(paper_rectangle(2.0));
  }
  System probe(sp);
  std::vector<std::uint32_t> shapes;
  for (const auto& k : kinds) probe.add_shape(k, rho);
  if (g.mixed) probe.add_shape(Disc(0.8), rho);
  for (int k = 0; k < g.n; ++k) shapes.push_back(static_cast<std::uint32_t>(k % (g.mixed ? 4 : 1)));
  const double L = box_side_for(probe, shapes, g.phi);
  sp.box = g.walls ? Box::walls(L, L) : Box::periodic(L, L);
  System s(sp);
  for (const auto& k : kinds) s.add_shape(k, rho);
  if (g.mixed) s.add_shape(Disc(0.8), rho);
  GasParams gp;
  gp.seed = g.seed;
  gp.velocity_sigma = 1.0;
  gp.angular_velocity_sigma = g.rotation ? 0.5 : 0.0;
  add_random_gas(s, shapes, gp);
  return s;
}

// Whether the system has moved some particle away from the slot it was added in.
bool reordered(const System& s) {
  for (std::uint32_t id = 0; id < s.particles().size(); ++id)
    if (s.index_of(id) != id) return true;
  return false;
}

// Largest difference of positions [m] (minimum image), angles and velocities between two
// systems, by particle id.
struct Difference {
  double position = 0.0, angle = 0.0, velocity = 0.0;
};
Difference difference(const System& a, const System& b) {
  Difference d;
  const Particles &p = a.particles(), &q = b.particles();
  for (std::uint32_t id = 0; id < p.size(); ++id) {
    const std::size_t i = a.index_of(id), j = b.index_of(id);
    Vec2 dx(p.x[i] - q.x[j], p.y[i] - q.y[j]);
    if (a.params().box.is_periodic()) dx = a.params().box.minimum_image(dx);
    d.position = std::max(d.position, dx.norm());
    d.angle = std::max(d.angle, std::abs(p.angle[i] - q.angle[j]));
    d.velocity = std::max({d.velocity, std::abs(p.vx[i] - q.vx[j]), std::abs(p.vy[i] - q.vy[j]),
                           std::abs(p.omega[i] - q.omega[j])});
  }
  return d;
}

// The gases that must match brute force: each with its steps.
struct MatchCase {
  const char* name;
  GasSpec gas;
  std::uint64_t steps;
};

std::vector<MatchCase> match_cases() {
  std::vector<MatchCase> cases;
  cases.push_back({"paper gas", GasSpec{}, 20000});
  GasSpec bare;
  bare.friction = false;
  bare.rotation = false;
  cases.push_back({"frictionless without rotation", bare, 20000});
  GasSpec walled;
  walled.walls = true;
  walled.mixed = true;
  walled.phi = 0.12;
  cases.push_back({"mixture with walls", walled, 10000});
  GasSpec sorted;
  sorted.reorder = true;
  sorted.skin = 0.5;  // frequent list builds, so reordering happens mid-run
  cases.push_back({"slots reordered at every list build", sorted, 20000});
  for (IntegratorKind k : {IntegratorKind::velocity_verlet, IntegratorKind::semi_implicit_euler}) {
    GasSpec g;
    g.integrator = k;
    cases.push_back({k == IntegratorKind::velocity_verlet ? "velocity Verlet" : "semi-implicit Euler", g, 10000});
  }
  return cases;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(simulation_system_activity)

// Where free flight is exact, activity-aware stepping follows brute force to
// round-off: the same collisions, positions, angles and velocities within
// 1e-8, the same energy, no late wake-up, and most particle-steps skipped.
BOOST_AUTO_TEST_CASE(matches_brute_force) {
  for (const MatchCase& c : match_cases()) {
    BOOST_TEST_CONTEXT(c.name) {
      const GasSpec& g = c.gas;
      const std::uint64_t steps = c.steps;
      const double tolerance = 1e-8;
      System brute = gas(g, Stepping::brute_force), active = gas(g, Stepping::activity);
      brute.run(steps);
      active.run(steps);
      const Difference d = difference(brute, active);
      BOOST_TEST_MESSAGE(c.name << ": n " << g.n << " steps " << steps << ": collisions " << brute.collisions() << " / "
                                << active.collisions() << ", position diff " << d.position << " m, velocity diff "
                                << d.velocity << ", awake share "
                                << active.activity_stats().awake_steps / (double(steps) * g.n) << ", skipped "
                                << active.activity_stats().skipped_steps);
      BOOST_TEST(active.activity_stats().late_wakes == 0u);
      BOOST_TEST(reordered(active) == g.reorder);
      if (g.reorder) BOOST_TEST(active.activity_stats().rebuilds > 2u);  // reordered mid-run, sleepers and all
      BOOST_TEST(brute.collisions() == active.collisions());
      BOOST_TEST(brute.collisions() > 0u);
      BOOST_TEST(d.position < tolerance);
      BOOST_TEST(d.angle < tolerance);
      BOOST_TEST(d.velocity < tolerance);
      BOOST_TEST(std::abs(brute.translational_energy() - active.translational_energy()) <=
                 1e-9 * brute.translational_energy());
      // It did what it is for: most particle-steps were not integrated.
      BOOST_TEST(active.activity_stats().awake_steps < 0.5 * double(steps) * g.n);
    }
  }
}

// With enough particles awake a team of threads steps them; any thread count
// gives the same bits (every integrator, periodic and walled boxes), in the
// state and in every step's contact statistics.
BOOST_AUTO_TEST_CASE(thread_count_does_not_change_a_single_bit) {
  std::vector<std::pair<std::string, GasSpec>> cases;
  for (IntegratorKind k : {IntegratorKind::gear_pc5, IntegratorKind::velocity_verlet, IntegratorKind::semi_implicit_euler}) {
    GasSpec g;
    g.phi = 0.2;
    g.min_awake = 8;  // so that this small gas is stepped by the team
    g.integrator = k;
    cases.emplace_back(to_string(k), g);
  }
  GasSpec walled;
  walled.phi = 0.2;
  walled.min_awake = 8;
  walled.walls = walled.mixed = true;
  cases.emplace_back("mixture with walls", walled);
  GasSpec sorted;
  sorted.phi = 0.2;
  sorted.min_awake = 8;
  sorted.reorder = true;
  sorted.skin = 0.5;
  cases.emplace_back("slots reordered at every list build", sorted);
  for (auto& [name, spec] : cases) {
    BOOST_TEST_CONTEXT(name) {
      std::vector<std::vector<double>> finals;
      // 1, 2 and 3 threads, 2 threads whose team alternates with one
      // thread in windows of 7 steps (TeamChoice, as a slow team would), and
      // 3 threads whose shares move at every step (three threads on two
      // cores are never equally fast).
      for (int threads : {1, 2, 3, -2, -3}) {
        GasSpec g = spec;
        g.threads = std::abs(threads);
        if (threads == -2) {
          g.probe_every = 1;
          g.window = 7;
        }
        if (threads == -3) g.balance_every = 1;
        System s = gas(g, Stepping::activity);
        std::size_t contacts = 0;
        std::vector<double> stats;
        for (int k = 0; k < 10000; ++k) {
          s.step();
          const ContactStats& c = s.contact_stats();
          contacts += c.contacts;
          stats.insert(stats.end(), {double(c.candidates), double(c.contacts), double(c.sliding), double(c.started),
                                     c.elastic_bound, c.max_depth_ratio, double(c.deepest_i), double(c.deepest_j),
                                     double(s.collisions())});
        }
        if (threads != 1) BOOST_TEST(s.team_use().team > 1000u);  // the team did step them, in contact
        if (threads == -2) BOOST_TEST(s.team_use().one_thread > 1000u);
        if (threads == -3) {  // the shares did move
          const auto shares = s.awake_shares();
          BOOST_TEST(shares.size() == 3u);
          BOOST_TEST((shares[0] != shares[1] || shares[1] != shares[2]));
        }
        BOOST_TEST(contacts > 1000u);
        BOOST_TEST(s.activity_stats().late_wakes == 0u);
        std::vector<double> v;
        const Particles& p = s.particles();
        for (const auto* q : {&p.x, &p.y, &p.angle, &p.vx, &p.vy, &p.omega})
          for (std::uint32_t id = 0; id < p.size(); ++id) v.push_back((*q)[s.index_of(id)]);
        v.insert(v.end(), stats.begin(), stats.end());
        finals.push_back(v);
      }
      BOOST_TEST(finals[0] == finals[1]);  // exact equality of every double
      BOOST_TEST(finals[0] == finals[2]);
      BOOST_TEST(finals[0] == finals[3]);
      BOOST_TEST(finals[0] == finals[4]);
    }
  }
}

BOOST_AUTO_TEST_CASE(a_team_stops_at_the_step_where_the_state_turns_non_finite) {
  // The finiteness guard's sum is taken by each thread of a team over its
  // own run of the awake list after its correction: a state gone
  // non-finite must stop the run at the same step, with the same message
  // (the particle, the time), on any thread count.
  auto stop = [](int threads) {
    GasSpec g;
    g.phi = 0.2;
    g.min_awake = 8;
    g.threads = threads;
    g.dt = 0.3;  // 300 times t_c / 50: the contacts blow up
    System s = gas(g, Stepping::activity);
    std::string what;
    try {
      s.run(20000);
    } catch (const SimulationError& e) {
      what = e.what();
    }
    if (threads > 1) BOOST_TEST(s.team_use().team > 0u);  // the team took the steps
    return std::make_pair(what, s.steps());
  };
  const auto one = stop(1);
  BOOST_TEST(one.first.find("non-finite") != std::string::npos);
  BOOST_TEST(one.second > 1u);
  BOOST_TEST(one.second < 20000u);
  for (const int threads : {2, 3}) {
    const auto other = stop(threads);
    BOOST_TEST(other.first == one.first);
    BOOST_TEST(other.second == one.second);
  }
}

BOOST_AUTO_TEST_CASE(free_flight_is_exact_and_costs_nothing) {
  // Two rods that never meet, in a periodic box: positions are x0 + v t
  // (wrapped), and nearly every step is passed over.
  SystemParams sp;
  sp.box = Box::periodic(40, 40);
  sp.dt = 2e-5;
  sp.stepping = Stepping::activity;
  System s(sp);
  const auto k = s.add_shape(paper_rectangle(5.0), 1.0);
  s.add_particle(k, Pose(5, 5, 0.0), Vec2(20.5, 0.0), 0.0);
  s.add_particle(k, Pose(5, 25, 0.0), Vec2(-20.5, 0.0), 0.0);
  const std::uint64_t steps = 100000;
  s.run(steps);
  const double t = s.time();
  const double x0 = std::fmod(5 + 20.5 * t, 40.0), x1 = std::fmod(5 - 20.5 * t + 80.0, 40.0);
  BOOST_TEST(std::abs(s.particles().x[s.index_of(0)] - x0) < 1e-12);
  BOOST_TEST(std::abs(s.particles().x[s.index_of(1)] - x1) < 1e-12);
  BOOST_TEST(s.particles().image_x[s.index_of(0)] == 1);
  BOOST_TEST(s.particles().image_x[s.index_of(1)] == -1);
  BOOST_TEST(s.activity_stats().skipped_steps > steps - 100);
  BOOST_TEST(s.steps() == steps);
}

BOOST_AUTO_TEST_CASE(checkpoint_resumes_bit_identically) {
  for (const bool sorted : {false, true}) {
  BOOST_TEST_CONTEXT("reordered slots: " << sorted) {
  GasSpec g;
  g.reorder = sorted;
  g.skin = sorted ? 0.5 : 0.0;
  System a = gas(g, Stepping::activity);
  a.run(7000);
  std::stringstream state;
  a.save_state(state);
  a.run(9000);
  System b = gas(g, Stepping::activity);
  b.load_state(state);
  b.run(9000);
  BOOST_TEST(b.time() == a.time());
  const Difference d = difference(a, b);
  BOOST_TEST(d.position == 0.0);
  BOOST_TEST(d.angle == 0.0);
  BOOST_TEST(d.velocity == 0.0);
  BOOST_TEST(a.activity_stats().wakes == b.activity_stats().wakes);
  BOOST_TEST(reordered(a) == sorted);
  }
  }
}

BOOST_AUTO_TEST_CASE(looking_does_not_change_the_run) {
  // particles() brings sleepers up to date; doing so every step must not
  // change the trajectory (nor the order reordering puts the slots in).
  for (const bool sorted : {false, true}) {
  BOOST_TEST_CONTEXT("reordered slots: " << sorted) {
  GasSpec g;
  g.reorder = sorted;
  g.skin = sorted ? 0.5 : 0.0;
  System a = gas(g, Stepping::activity), b = gas(g, Stepping::activity);
  double sink = 0.0;
  for (int k = 0; k < 5000; ++k) {
    a.step();
    sink += a.particles().x[0];
  }
  b.run(5000);
  BOOST_TEST(std::isfinite(sink));
  const Difference d = difference(a, b);
  BOOST_TEST(d.position == 0.0);
  BOOST_TEST(d.velocity == 0.0);
  for (std::uint32_t id = 0; id < a.particles().size(); ++id) BOOST_TEST(a.index_of(id) == b.index_of(id));
  }
  }
}

BOOST_AUTO_TEST_CASE(velocities_set_from_outside_are_followed) {
  GasSpec g;
  System brute = gas(g, Stepping::brute_force), active = gas(g, Stepping::activity);
  brute.run(3000);
  active.run(3000);
  for (System* s : {&brute, &active})
    for (std::uint32_t id = 0; id < 120; id += 7) s->set_velocity(s->index_of(id), Vec2(-2.0, 1.0), 0.3);
  brute.run(5000);
  active.run(5000);
  BOOST_TEST(difference(brute, active).position < 1e-8);
  BOOST_TEST(brute.collisions() == active.collisions());
}

BOOST_AUTO_TEST_CASE(bad_parameters_are_refused) {
  SystemParams sp;
  sp.stepping = Stepping::activity;
  sp.activity.wake_margin_steps = 1;
  BOOST_CHECK_THROW(System{sp}, InvalidArgument);
  sp.activity.wake_margin_steps = 3;
  sp.activity.skin = -1.0;
  BOOST_CHECK_THROW(System{sp}, InvalidArgument);
  sp.activity.skin = 0.0;
  sp.activity.min_sleep_steps = 0;
  BOOST_CHECK_THROW(System{sp}, InvalidArgument);
}

BOOST_AUTO_TEST_SUITE_END()
