// bench_cooling: how the speed of activity-aware stepping evolves as the
// paper's gas cools, against brute force measured in the same run.
//
// The gas of paper_gas.hpp (N rectangles 1 x 5, phi 0.07, t_c = 1e-3 s,
// dt = t_c / 50) cools freely with activity-aware stepping until E/E0
// reaches the last target or the wall-clock budget runs out. Brute force
// integrates every particle every step, and its cost per step grows with
// the number of contacts: at each report a brute-force copy of the present
// state (positions, velocities; springs and integrator history restart)
// is timed over 1000 steps, and the speed-up is activity-aware simulated
// time per wall second over the preceding stretch divided by that copy's.
//
// Usage: bench_cooling [gamma_N 1/s] [wall budget s] [N] [threads]
//        (defaults 1, 600, 3000, 1; the brute-force copies run on as many)
// Prints a line per doubling of simulated time, and the times at which
// E/E0 first fell below 1e-1, 1e-2 and 1e-3; every 5 minutes of wall time
// a progress line (t, E/E0) goes to stderr.
#include "paper_gas.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>

using namespace polydem;
using namespace polydem::bench;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Brute force on a copy of s's present state: simulated s per wall s over `steps`.
double brute_speed_now(const System& s, std::uint64_t steps) {
  SystemParams sp = s.params();
  sp.stepping = Stepping::brute_force;
  System b(sp);
  for (std::size_t k = 0; k < s.shape_count(); ++k)
    b.add_shape(s.shape(static_cast<std::uint32_t>(k)), s.particles().mass[0] / s.shape(0).area());
  const Particles& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i)
    b.add_particle(p.shape[i], Pose(p.x[i], p.y[i], p.angle[i]), Vec2(p.vx[i], p.vy[i]), p.omega[i]);
  b.step();
  const auto t0 = std::chrono::steady_clock::now();
  b.run(steps);
  return static_cast<double>(steps) * sp.dt / seconds_since(t0);
}
}  // namespace

int main(int argc, char** argv) {
  try {
    PaperGas g;
    g.gamma_n = argc > 1 ? std::atof(argv[1]) : 1.0;
    const double budget = argc > 2 ? std::atof(argv[2]) : 600.0;
    g.n = argc > 3 ? std::atoi(argv[3]) : 3000;
    g.threads = argc > 4 ? std::atoi(argv[4]) : 1;
    if (!(g.gamma_n >= 0.0) || !(budget > 0.0) || g.n < 2 || g.threads < 1 || g.threads > 256) {
      std::fprintf(stderr, "usage: bench_cooling [gamma_N >= 0 1/s] [wall budget > 0 s] [N >= 2] [threads 1..256]\n");
      return 2;
    }
    const double dt = g.tc / 50.0;
    g.stepping = Stepping::activity;
    System s = make_paper_gas(g);
    s.step();
    const double brute0 = brute_speed_now(s, 2000);
    std::printf("N = %d rectangles 1 x 5, phi 0.07, t_c 1e-3 s, dt %.0e s, gamma_N %g 1/s, %d thread(s); brute force "
                "at the start %.3e particle-steps/s = %.4f simulated s per wall s\n",
                g.n, dt, g.gamma_n, g.threads, brute0 / dt * g.n, brute0);
    std::printf("%10s %11s %11s %9s %9s %12s %12s %9s %8s %10s\n", "t [s]", "E/E0", "R/R0", "contacts", "awake %",
                "sim s/wall s", "brute force", "speed-up", "wall [s]", "late wakes");
    const double e0 = s.translational_energy(), r0 = s.rotational_energy();
    auto start = std::chrono::steady_clock::now();
    double brute_wall = 0.0;  // wall time spent timing brute-force copies, not counted
    double next_report = 0.01, last_t = s.time(), last_wall = 0.0, last_awake = s.activity_stats().awake_steps;
    std::uint64_t last_steps = s.steps();
    const double targets[] = {1e-1, 1e-2, 1e-3};
    double reached[3] = {0, 0, 0}, reached_wall[3] = {0, 0, 0};
    int next_target = 0;
    double next_progress = 300.0;  // [wall s]
    while (next_target < 3) {
      s.run(5000);
      const double e = s.translational_energy() / e0;
      const double wall = seconds_since(start) - brute_wall;
      if (wall >= next_progress) {
        std::fprintf(stderr, "progress: t = %.2f s, E/E0 = %.4e, wall %.0f s\n", s.time(), e, wall);
        next_progress += 300.0;
      }
      while (next_target < 3 && e < targets[next_target]) {
        reached[next_target] = s.time();
        reached_wall[next_target] = wall;
        std::fprintf(stderr, "reached E/E0 = %.0e at t = %.4g s after %.1f s of wall time\n", targets[next_target],
                     s.time(), wall);
        ++next_target;
      }
      if (s.time() >= next_report || next_target == 3 || wall > budget) {
        const double span = s.time() - last_t, wspan = wall - last_wall;
        const double awake = (s.activity_stats().awake_steps - last_awake) / (double(s.steps() - last_steps) * g.n);
        const auto b0 = std::chrono::steady_clock::now();
        const double brute = brute_speed_now(s, 1000);
        brute_wall += seconds_since(b0);
        std::printf("%10.3f %11.4e %11.4e %9zu %9.3f %12.3f %12.4f %9.1f %8.1f %10llu\n", s.time(), e,
                    s.rotational_energy() / r0, s.contact_stats().contacts, 100.0 * awake, span / wspan, brute,
                    span / wspan / brute, wall, static_cast<unsigned long long>(s.activity_stats().late_wakes));
        std::fflush(stdout);
        last_t = s.time();
        last_wall = wall;
        last_awake = s.activity_stats().awake_steps;
        last_steps = s.steps();
        next_report = 2.0 * s.time();
      }
      if (wall > budget) break;
    }
    for (int k = 0; k < 3; ++k) {
      if (k < next_target)
        std::printf("E/E0 = %.0e at t = %.4g s after %.1f s of wall time\n", targets[k], reached[k], reached_wall[k]);
      else
        std::printf("E/E0 = %.0e not reached within the budget (t = %.4g s, E/E0 = %.3e)\n", targets[k], s.time(),
                    s.translational_energy() / e0);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_cooling: %s\n", e.what());
    return 1;
  }
  return 0;
}
