// Micro-benchmarks of the step's kernels (Google Benchmark): Gear PC5 over
// all particles (with history, and quiet: free flight), over a 1% subset
// (activity-aware stepping), the gap bound that schedules sleepers, and the
// force pass on a lattice where every particle touches its neighbours.
//
// Run: build/apps/bench/bench_kernels --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "polydem/geometry/separation.hpp"
#include "polydem/geometry/shapes.hpp"
#include "polydem/integrate/integrator.hpp"
#include "polydem/simulation/system.hpp"

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

using namespace polydem;

namespace {

Particles free_particles(std::size_t n) {
  Particles p;
  std::mt19937_64 g(5);
  std::normal_distribution<double> v(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) p.push_back(0, 1.0, 1.0, double(i), 0.0, 0.0, v(g), v(g), v(g));
  return p;
}

// predict + correct, all particles; with_history: every particle under a
// force (its history never quiet), else free flight (quiet blocks).
void BM_gear_all(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  const bool with_history = state.range(1) != 0;
  Particles p = free_particles(n);
  GearPC5 g;
  g.reset(p);
  for (auto _ : state) {
    g.predict(p, 2e-5, true);
    if (with_history)
      for (std::size_t i = 0; i < n; ++i) p.fx[i] = p.fy[i] = p.torque[i] = -p.x[i] * 1e-3;
    g.correct(p, 2e-5, true);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
  state.SetLabel(with_history ? "under force" : "free flight");
}
BENCHMARK(BM_gear_all)->Args({3000, 1})->Args({3000, 0})->Args({100000, 1})->Args({100000, 0});

// The same on a scattered 1% of the particles (a listed Selection).
void BM_gear_subset(benchmark::State& state) {
  const std::size_t n = static_cast<std::size_t>(state.range(0));
  Particles p = free_particles(n);
  GearPC5 g;
  g.reset(p);
  std::vector<std::uint32_t> which;
  for (std::size_t i = 0; i < n; i += 100) which.push_back(static_cast<std::uint32_t>(i));
  for (auto _ : state) {
    g.prepare_step(p, 2e-5, true);
    g.predict(p, Selection::of(which), 2e-5, true);
    for (const std::uint32_t i : which) p.fx[i] = p.fy[i] = p.torque[i] = -p.x[i] * 1e-3;
    g.correct(p, Selection::of(which), 2e-5, true);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(which.size()));
}
BENCHMARK(BM_gear_subset)->Arg(3000)->Arg(100000);

// separation_bound on 1 x 5 rectangles at random poses within reach.
void BM_separation_bound(benchmark::State& state) {
  const Shape r = paper_rectangle(5.0);
  std::mt19937_64 g(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Transform> xa, xb;
  for (int k = 0; k < 1024; ++k) {
    xa.emplace_back(Vec2(0, 0), Rot::from_angle(3.2 * u(g)));
    xb.emplace_back(Vec2(6.0 * u(g), 6.0 * u(g)), Rot::from_angle(3.2 * u(g)));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(separation_bound(r, xa[k], r, xb[k]));
    k = (k + 1) & 1023;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_separation_bound);

// One brute-force step of rods 1 x 5 on a lattice, each pressed 1% into its
// neighbours along x and y (about 2 contacts per particle): the force pass
// dominates; the rate is per contact.
void BM_force_pass(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  SystemParams sp;
  AreaLaw::Params law;
  law.k_n = 4e2;
  law.gamma_n = 1e3;
  sp.contact.normal = law;
  sp.contact.tangential = CundallStrack::Params{40.0, 1e3 / 3.0, 0.25};
  sp.dt = 2e-5;
  sp.neighbours.skin = 0.5;
  sp.allow_unstable_dt = true;
  sp.guards.interval = 0;
  sp.box = Box::periodic(4.95 * side, 0.99 * side);
  System s(sp);
  const auto k = s.add_shape(paper_rectangle(5.0), 2.0 * 4e2 / (M_PI * M_PI * 1e6));
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) s.add_particle(k, Pose(4.95 * i + 2.5, 0.99 * j + 0.5, 0.0));
  s.step();
  for (auto _ : state) s.step();
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.contact_stats().contacts));
  state.SetLabel(std::to_string(s.contact_stats().contacts) + " contacts");
}
BENCHMARK(BM_force_pass)->Arg(40);

}  // namespace

BENCHMARK_MAIN();
