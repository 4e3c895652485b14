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
#include "support/determinism_scenes.hpp"

#include <boost/test/unit_test.hpp>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

using namespace polydem;
using namespace polydem::testing;

namespace {

struct Expected {
  Scene scene;
  IntegratorKind integrator;
  Stepping stepping;
  std::uint64_t hash;
};

constexpr int kSteps = 5000;

// The hashes after kSteps steps (run(kSteps)), the same for 1, 2 and 3 threads
// (and on any number of MPI ranks, both steppers: tests/parallel).
// Updated on purpose only; say why in the commit and the changelog. Last
// changes: (2026-12-24) activity-aware stepping's schedule takes every
// decision from the state the step left and applies them after (no
// decision depends on the order of the particles, so that a system spread
// over MPI ranks decides alike), and a sleeper woken by the schedule's
// conservative bound against neighbours that fall asleep with it; all
// activity-aware hashes changed, on every rank count the same. (2026-12-23)
// mixed_periodic's reorder sorts the slots by (cell, id) instead of keeping
// the previous order within a cell, so that every process of a system
// spread over MPI ranks orders its particles alike.
const Expected kExpected[] = {
    {Scene::mixed_periodic, IntegratorKind::gear_pc5, Stepping::brute_force, 0xefa1094b22774ea9ull},
    {Scene::mixed_periodic, IntegratorKind::gear_pc5, Stepping::activity, 0xf54cbf1d92b54280ull},
    {Scene::mixed_periodic, IntegratorKind::velocity_verlet, Stepping::brute_force, 0x711c1340083e42d7ull},
    {Scene::mixed_periodic, IntegratorKind::velocity_verlet, Stepping::activity, 0x749ab0b9459bd39aull},
    {Scene::mixed_periodic, IntegratorKind::semi_implicit_euler, Stepping::brute_force, 0x5a06f1807bfdb3d8ull},
    {Scene::mixed_periodic, IntegratorKind::semi_implicit_euler, Stepping::activity, 0xd57a487e3a8f18b2ull},
    {Scene::discs_walls, IntegratorKind::gear_pc5, Stepping::brute_force, 0xf13e5651a54d803cull},
    {Scene::discs_walls, IntegratorKind::gear_pc5, Stepping::activity, 0x180da26d98ae4addull},
    {Scene::discs_walls, IntegratorKind::velocity_verlet, Stepping::brute_force, 0x040459c1c32f07c5ull},
    {Scene::discs_walls, IntegratorKind::velocity_verlet, Stepping::activity, 0x6161ea391c9c8e6bull},
    {Scene::discs_walls, IntegratorKind::semi_implicit_euler, Stepping::brute_force, 0x16f507164f8b539cull},
    {Scene::discs_walls, IntegratorKind::semi_implicit_euler, Stepping::activity, 0x0423ab7d92d18698ull},
    {Scene::hertz_discs, IntegratorKind::gear_pc5, Stepping::brute_force, 0x2747135a15548004ull},
    {Scene::hertz_discs, IntegratorKind::gear_pc5, Stepping::activity, 0xd3984f71a8720bffull},
    {Scene::hertz_discs, IntegratorKind::velocity_verlet, Stepping::brute_force, 0x5377d018ae889ab7ull},
    {Scene::hertz_discs, IntegratorKind::velocity_verlet, Stepping::activity, 0xf13b8682414fe6a8ull},
    {Scene::hertz_discs, IntegratorKind::semi_implicit_euler, Stepping::brute_force, 0x7519a4a7667340a5ull},
    {Scene::hertz_discs, IntegratorKind::semi_implicit_euler, Stepping::activity, 0xcc1bb138377f658aull},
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
    // The start's forces computed before the first step (what polydem-run
    // does for its first sample's contact count): the same run.
    System d = make(Scene::mixed_periodic, IntegratorKind::gear_pc5, stepping, 2);
    d.prepare_forces();
    d.run(kSteps);
    BOOST_TEST_CONTEXT(to_string(stepping)) { BOOST_TEST(state_hash(a) == state_hash(d)); }
  }
  // Two discs that touch at the start: counted before a step.
  SystemParams p;
  p.box = Box::periodic(20.0, 20.0);
  p.dt = 1e-5;
  System two(p);
  const auto disc = two.add_shape(Disc(0.5), 1.0);
  two.add_particle(disc, Pose(5.0, 5.0, 0.0), Vec2::Zero(), 0.0);
  two.add_particle(disc, Pose(5.9, 5.0, 0.0), Vec2::Zero(), 0.0);
  BOOST_TEST(two.contact_stats().contacts == 0u);
  two.prepare_forces();
  BOOST_TEST(two.contact_stats().contacts == 1u);
  BOOST_TEST(two.steps() == 0u);
}
