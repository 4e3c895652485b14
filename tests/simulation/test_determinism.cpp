// Fixed-hash determinism: a few small scenes stepped with each integrator
// and each stepping, on one thread and on a team of two, must end in the
// state whose hash is checked in below. Any change to the engine that
// changes results, even by one bit, fails here; such a change must update
// these hashes on purpose, with the reason in the commit and in
// CHANGELOG.md. To print the hashes of the current build:
//   POLYDEM_PRINT_HASHES=1 build/tests/test_simulation_determinism
//
// The team cases force the team on (no size threshold, no timing choice),
// so that the two-thread code paths run even on these small systems, and one
// scene reorders its slots every few list builds.
#include "polydem/geometry/shapes.hpp"
#include "polydem/geometry/voronoi.hpp"
#include "polydem/simulation/state_hash.hpp"
#include "polydem/simulation/system.hpp"
#include "support/random_pairs.hpp"

#include <boost/test/unit_test.hpp>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

using namespace polydem;
using polydem::testing::Rng;

namespace {

enum class Scene { mixed_periodic, discs_walls, hertz_discs };

const char* name(Scene s) {
  switch (s) {
    case Scene::mixed_periodic: return "mixed_periodic";
    case Scene::discs_walls: return "discs_walls";
    case Scene::hertz_discs: return "hertz_discs";
  }
  return "?";
}

// Team settings that make a team of `threads` take every step it can.
void force_team(SystemParams& sp, int threads) {
  sp.threads.count = threads;
  sp.threads.min_particles = 0;
  sp.threads.min_awake = 1;
  sp.threads.probe_every = 0;  // always the team, never timed against one thread
}

// A dense gas on a loose grid, random velocities and spins from `seed`.
void add_grid_gas(System& s, const std::vector<std::uint32_t>& shapes, int n, int cols, double pitch, double speed,
                  std::uint64_t seed) {
  Rng rng(seed);
  for (int k = 0; k < n; ++k) {
    const double x = pitch * (k % cols) + 0.5 * pitch, y = pitch * (k / cols) + 0.5 * pitch;
    s.add_particle(shapes[static_cast<std::size_t>(k) % shapes.size()], Pose(x, y, rng.uniform(-M_PI, M_PI)),
                   Vec2(rng.uniform(-speed, speed), rng.uniform(-speed, speed)), rng.uniform(-2, 2));
  }
}

System make(Scene scene, IntegratorKind integ, Stepping stepping, int threads) {
  SystemParams sp;
  sp.integrator = integ;
  sp.stepping = stepping;
  force_team(sp, threads);
  sp.guards.interval = 50;
  switch (scene) {
    case Scene::mixed_periodic: {
      // The paper's laws on rectangles, a Voronoi cell and a disc; slots
      // reordered every two list builds.
      sp.box = Box::periodic(32.0, 24.0);
      AreaLaw::Params law;
      law.k_n = 4e2;
      law.gamma_n = 50.0;
      sp.contact.normal = law;
      sp.contact.tangential = CundallStrack::Params{40.0, 50.0 / 3.0, 0.25};
      sp.dt = 2e-4;
      sp.neighbours.skin = 0.3;
      sp.neighbours.reorder_every = 2;
      sp.neighbours.reorder_min_particles = 0;
      System s(sp);
      VoronoiParams vp;
      vp.seed = 7;
      const auto cells = voronoi_polygons(vp);
      const std::vector<std::uint32_t> shapes{s.add_shape(paper_rectangle(1.0), 0.1),
                                              s.add_shape(paper_rectangle(3.0), 0.1), s.add_shape(cells[3], 0.1),
                                              s.add_shape(Disc(0.6), 0.1)};
      add_grid_gas(s, shapes, 48, 8, 3.6, 6.0, 11);
      return s;
    }
    case Scene::discs_walls: {
      // Linear spring-dashpot discs of two sizes in a walled box, with friction.
      sp.box = Box::walls(12.0, 12.0);
      LinearDepthLaw::Params law;
      law.k_n = 1e3;
      law.gamma_n = 20.0;
      sp.contact.normal = law;
      sp.contact.tangential = CundallStrack::Params{300.0, 5.0, 0.4};
      sp.dt = 1e-4;
      System s(sp);
      const std::vector<std::uint32_t> shapes{s.add_shape(Disc(0.5), 1.0), s.add_shape(Disc(0.35), 1.0)};
      add_grid_gas(s, shapes, 36, 6, 1.3, 4.0, 23);
      return s;
    }
    case Scene::hertz_discs: {
      // Viscoelastic Hertz discs, frictionless, periodic.
      sp.box = Box::periodic(10.0, 10.0);
      HertzLaw::Params law;
      law.rho = 1e5;
      law.dissipation = 1e-3;
      sp.contact.normal = law;
      sp.dt = 5e-5;
      sp.peak_speed = 5.0;
      System s(sp);
      const std::vector<std::uint32_t> shapes{s.add_shape(Disc(0.5), 1.0)};
      add_grid_gas(s, shapes, 25, 5, 1.15, 3.0, 31);
      return s;
    }
  }
  throw std::logic_error("unknown scene");
}

struct Expected {
  Scene scene;
  IntegratorKind integrator;
  Stepping stepping;
  std::uint64_t hash;
};

constexpr int kSteps = 5000;

// The hashes after kSteps steps (run(kSteps)), the same for 1, 2 and 3 threads.
// Updated on purpose only; say why in the commit and the changelog.
const Expected kExpected[] = {
    {Scene::mixed_periodic, IntegratorKind::gear_pc5, Stepping::brute_force, 0x3c8e83769b4de135ull},
    {Scene::mixed_periodic, IntegratorKind::gear_pc5, Stepping::activity, 0x18e76f1f07a8502full},
    {Scene::mixed_periodic, IntegratorKind::velocity_verlet, Stepping::brute_force, 0x752d343c26bcf624ull},
    {Scene::mixed_periodic, IntegratorKind::velocity_verlet, Stepping::activity, 0xafc75840356e5cebull},
    {Scene::mixed_periodic, IntegratorKind::semi_implicit_euler, Stepping::brute_force, 0x51cb80c380cd4fb8ull},
    {Scene::mixed_periodic, IntegratorKind::semi_implicit_euler, Stepping::activity, 0xf63907a12e793e1full},
    {Scene::discs_walls, IntegratorKind::gear_pc5, Stepping::brute_force, 0xf13e5651a54d803cull},
    {Scene::discs_walls, IntegratorKind::gear_pc5, Stepping::activity, 0xa8aeb8c7b14690f7ull},
    {Scene::discs_walls, IntegratorKind::velocity_verlet, Stepping::brute_force, 0x040459c1c32f07c5ull},
    {Scene::discs_walls, IntegratorKind::velocity_verlet, Stepping::activity, 0x93432a1ba913e349ull},
    {Scene::discs_walls, IntegratorKind::semi_implicit_euler, Stepping::brute_force, 0x16f507164f8b539cull},
    {Scene::discs_walls, IntegratorKind::semi_implicit_euler, Stepping::activity, 0xde0c3220de32a1b7ull},
    {Scene::hertz_discs, IntegratorKind::gear_pc5, Stepping::brute_force, 0x2747135a15548004ull},
    {Scene::hertz_discs, IntegratorKind::gear_pc5, Stepping::activity, 0x8178c3394c855469ull},
    {Scene::hertz_discs, IntegratorKind::velocity_verlet, Stepping::brute_force, 0x5377d018ae889ab7ull},
    {Scene::hertz_discs, IntegratorKind::velocity_verlet, Stepping::activity, 0x6e524c283121d71full},
    {Scene::hertz_discs, IntegratorKind::semi_implicit_euler, Stepping::brute_force, 0x7519a4a7667340a5ull},
    {Scene::hertz_discs, IntegratorKind::semi_implicit_euler, Stepping::activity, 0xf3e97f338d375610ull},
};

std::string label(const Expected& e, int threads) {
  return std::string(name(e.scene)) + " / " + to_string(e.integrator) + " / " + to_string(e.stepping) + " / " +
         std::to_string(threads) + (threads == 1 ? " thread" : " threads");
}

}  // namespace

BOOST_AUTO_TEST_CASE(every_scene_integrator_and_stepping_ends_in_its_checked_in_state) {
  const bool print = std::getenv("POLYDEM_PRINT_HASHES") != nullptr;
  for (const Expected& e : kExpected) {
    for (int threads : {1, 2, 3}) {  // 3: a slice gets its forces from two earlier ones
      System s = make(e.scene, e.integrator, e.stepping, threads);
      s.run(kSteps);
      const std::uint64_t h = state_hash(s);
      if (print)
        std::printf("%-60s 0x%016" PRIx64 "ull  (%" PRIu64 " collisions)\n", label(e, threads).c_str(), h,
                    s.collisions());
      BOOST_TEST_CONTEXT(label(e, threads)) {
        BOOST_TEST(s.collisions() > 0u);  // the scene does collide: the hash covers contact physics
        BOOST_TEST(h == e.hash, "state hash 0x" << std::hex << h << " differs from the checked-in 0x" << e.hash);
      }
    }
  }
}

// The hash is a function of the state alone: a step-by-step loop and run(n)
// end in the same state (run() keeps its team over many steps), and a state
// saved and loaded into a fresh System continues to the same hash.
BOOST_AUTO_TEST_CASE(step_loops_run_and_checkpoints_agree_on_the_hash) {
  for (Stepping stepping : {Stepping::brute_force, Stepping::activity}) {
    System a = make(Scene::mixed_periodic, IntegratorKind::gear_pc5, stepping, 2);
    System b = make(Scene::mixed_periodic, IntegratorKind::gear_pc5, stepping, 2);
    a.run(kSteps);
    for (int k = 0; k < kSteps / 2; ++k) b.step();
    std::stringstream saved;
    b.save_state(saved);
    System c = make(Scene::mixed_periodic, IntegratorKind::gear_pc5, stepping, 1);
    c.load_state(saved);
    c.run(kSteps - kSteps / 2);
    BOOST_TEST_CONTEXT(to_string(stepping)) { BOOST_TEST(state_hash(a) == state_hash(c)); }
  }
}
