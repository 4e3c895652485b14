// bench_lasting: activity-aware stepping of a gas with lasting contacts, on
// 1 and 2 threads.
//
// Strong damping (gamma_N = 1e3 1/s) glues colliding pairs of the paper's
// gas (paper_gas.hpp), so that a growing share of particles stays awake
// for good: the expensive case of activity-aware stepping. The gas cools
// for `evolve` simulated seconds (one thread; the state is kept in
// `state file` when one is named, and read from it on the next run), then
// each variant continues from that state for `steps` steps, `repeats`
// times: median simulated s per wall s, its ratio to one thread measured in
// the same run, and a hash of the final state (equal for every thread count).
// Two threads run twice: as the System chooses (each window of steps to
// the team or to one thread, whichever ran faster lately) and always the
// team. Then brute force on 1 and 2 threads from the same particles (Gear's
// history and the springs restarted): the cost per step of the other
// scheme once half the gas is awake.
// Then a census of the lasting contacts: the quantiles of their chords (the
// overlap's area gradient, so the area law's normal stiffness is k_n times
// the chord) and normal speeds, and over `steps` more steps, how many steps
// held a contact stiffer than 1/25 of a face-on one (one that a step five
// times longer would not resolve as well as dt resolves a face-on
// collision) and how many contacts began: whether steps that grow while
// every contact is soft would pay.
//
// Then, for each SCHEME given (INTEGRATOR/K: gear, verlet or euler at
// dt = t_c/K), activity-aware stepping on 1 and 2 threads (as the System
// chooses, and always the team: a short run's choice gives a third of its
// steps to the one thread it times first) from the same particles (the
// history restarted, as for brute force): the speed of another scheme and
// step on the same state, its ratio to the default (Gear at t_c/50) on one
// thread measured in the same run. Which of them
// is accurate enough is the time-step study's answer (docs/TIME_STEP.md),
// not this bench's.
//
// Usage: bench_lasting [N] [evolve s] [steps] [repeats] [state file] [SCHEME...]
//        (defaults 3000 20 2000 5, no file, no scheme; e.g. verlet/20)
#include "paper_gas.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace polydem;
using namespace polydem::bench;

namespace {
// The contacts of the last force pass, seen again at the present positions.
struct Census {
  std::vector<double> chord, normal_speed;  // [m], [m/s]
};

Census census(const System& s) {
  Census c;
  const Particles& p = s.particles();
  const Box& box = s.params().box;
  for (const CandidatePair& q : s.pair_list().pairs()) {
    if (!q.in_contact) continue;
    const Vec2 d = box.minimum_image(Vec2(p.x[q.j] - p.x[q.i], p.y[q.j] - p.y[q.i]));
    const Transform xi(Vec2(p.x[q.i], p.y[q.i]), Rot::from_angle(p.angle[q.i]));
    const Transform xj(xi.position + d, Rot::from_angle(p.angle[q.j]));
    const ContactGeometry g = collide(s.shape(p.shape[q.i]), xi, s.shape(p.shape[q.j]), xj, s.params().tolerances, true);
    if (!g.touching) continue;
    Vec2 v(p.vx[q.j] - p.vx[q.i], p.vy[q.j] - p.vy[q.i]);
    v += p.omega[q.j] * perp_ccw(g.arm_j) - p.omega[q.i] * perp_ccw(g.arm_i);
    c.chord.push_back(g.chord_length);
    c.normal_speed.push_back(std::abs(v.dot(g.normal)));
  }
  return c;
}

double quantile(std::vector<double> v, double f) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(f * static_cast<double>(v.size() - 1))];
}

// The same particles (positions, velocities, shapes) for another stepping,
// scheme or step on `threads` threads: the integrator's history and the
// springs start afresh, so the trajectory is not the original's, only its
// cost is comparable.
System copy_as(const System& a, Stepping stepping, IntegratorKind integrator, double dt, int threads, bool choose) {
  SystemParams sp = a.params();
  sp.stepping = stepping;
  sp.integrator = integrator;
  sp.dt = dt;
  sp.threads.count = threads;
  if (!choose) sp.threads.probe_every = 0;
  System s(sp);
  const Particles& p = a.particles();
  for (std::uint32_t k = 0; k < a.shape_count(); ++k) {
    std::size_t i = 0;
    while (i < p.size() && p.shape[i] != k) ++i;
    s.add_shape(a.shape(k), i < p.size() ? p.mass[i] / a.shape(k).area() : 1.0);
  }
  for (std::size_t i = 0; i < p.size(); ++i)
    s.add_particle(p.shape[i], Pose(p.x[i], p.y[i], p.angle[i]), Vec2(p.vx[i], p.vy[i]), p.omega[i]);
  return s;
}

PaperGas strong_gas(int n, int threads, bool choose = true) {
  PaperGas g;
  g.n = n;
  g.gamma_n = 1e3;
  g.stepping = Stepping::activity;
  g.threads = threads;
  g.choose = choose;
  return g;
}

// A variant's threads (-2: two, always the team) and its label.
const char* label(int code) { return code == 1 ? "1 thread " : code == 2 ? "2 threads" : "2 threads, always the team"; }

// One variant timed `repeats` times: `make` builds a System ready to step,
// which then takes `count` steps; the speeds sorted, the rest as the last
// run ended. `after(system, repeat)` sees each run once it is timed.
struct Timed {
  std::vector<double> speed;   // simulated s per wall s, ascending
  double awake = 0.0;          // share of the particle-steps integrated
  double team = 0.0;           // % of the steps by the team
  std::size_t contacts = 0;
  std::uint64_t hash = 0;
  double median() const { return speed[speed.size() / 2]; }
};

template <class Make, class After>
Timed time_variant(int repeats, std::uint64_t count, int n, Make make, After after) {
  Timed t;
  for (int r = 0; r < repeats; ++r) {
    System s = make();
    const double t_start = s.time();
    const double a0 = s.activity_stats().awake_steps;
    const auto t0 = std::chrono::steady_clock::now();
    s.run(count);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t.speed.push_back((s.time() - t_start) / wall);
    t.awake = (s.activity_stats().awake_steps - a0) / (static_cast<double>(count) * n);
    t.contacts = s.contact_stats().contacts;
    t.hash = state_hash(s);
    t.team = 100.0 * s.team_use().team_fraction();
    after(s, r);
  }
  std::sort(t.speed.begin(), t.speed.end());
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const int n = argc > 1 ? std::atoi(argv[1]) : 3000;
    const double evolve = argc > 2 ? std::atof(argv[2]) : 20.0;
    const int steps = argc > 3 ? std::atoi(argv[3]) : 2000;
    const int repeats = argc > 4 ? std::atoi(argv[4]) : 5;
    const std::string file = argc > 5 ? argv[5] : "";
    struct Scheme {
      IntegratorKind kind;
      double k;  // dt = t_c / k
      std::string text;
    };
    std::vector<Scheme> schemes;
    for (int a = 6; a < argc; ++a) {
      const std::string t = argv[a];
      const auto slash = t.find('/');
      const auto kind = integrator_named(t.substr(0, slash == std::string::npos ? t.size() : slash));
      char* end = nullptr;
      const double k = slash == std::string::npos ? 0.0 : std::strtod(t.c_str() + slash + 1, &end);
      if (!kind || slash == std::string::npos || end == t.c_str() + slash + 1 || *end != '\0' || !(k >= 2.0 && k <= 1e4)) {
        std::fprintf(stderr, "bench_lasting: scheme '%s': expected INTEGRATOR/K (gear, verlet or euler; dt = t_c/K, "
                     "K from 2 to 10000), e.g. verlet/20\n", t.c_str());
        return 2;
      }
      schemes.push_back({*kind, k, t});
    }
    if (n < 2 || !(evolve >= 0.0) || steps < 1 || repeats < 1) {
      std::fprintf(stderr, "usage: bench_lasting [N >= 2] [evolve >= 0 s] [steps >= 1] [repeats >= 1] [state file] "
                   "[INTEGRATOR/K...]\n");
      return 2;
    }
    std::string state;
    {
      std::ifstream in(file, std::ios::binary);
      if (!file.empty() && in) {
        std::ostringstream b;
        b << in.rdbuf();
        state = b.str();
      }
    }
    if (state.empty()) {
      System s = make_paper_gas(strong_gas(n, 1));
      const auto t0 = std::chrono::steady_clock::now();
      while (s.time() < evolve) s.run(1000);
      std::ostringstream o;
      s.save_state(o);
      state = o.str();
      std::printf("evolved to t = %.2f s in %.1f s of wall time\n", s.time(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      if (!file.empty()) {
        std::ofstream out(file, std::ios::binary);
        out << state;
        if (!out) throw std::runtime_error("cannot write the state file '" + file + "'");
      }
    }
    // The evolved state in a System of `threads` threads (stepping and
    // choice as strong_gas gives them).
    auto loaded = [&](int threads, bool choose) {
      System s = make_paper_gas(strong_gas(n, threads, choose));
      std::istringstream in(state);
      s.load_state(in);
      return s;
    };
    auto nothing = [](System&, int) {};
    const auto count = static_cast<std::uint64_t>(steps);
    double base = 0.0;
    for (int code : {1, 2, -2}) {
      const int threads = std::abs(code);
      const Timed t = time_variant(repeats, count, n, [&] { return loaded(threads, code > 0); }, nothing);
      if (threads == 1) base = t.median();
      std::printf("N = %d, gamma_N 1e3 1/s, from t = %.1f s, %d steps x %d: %s %.4f simulated s per wall s "
                  "(min %.4f, max %.4f) ratio %.3f; awake %.1f%%, %zu contacts; state %016llx",
                  n, evolve, steps, repeats, label(code), t.median(), t.speed.front(), t.speed.back(),
                  t.median() / base, 100.0 * t.awake, t.contacts, static_cast<unsigned long long>(t.hash));
      if (threads > 1) std::printf("; %.0f%% of the steps by the team", t.team);
      std::printf("\n");
    }
    // Brute force from the same particles: its cost per step when half the
    // gas is awake in lasting contacts, on 1 and 2 threads.
    for (int code : {1, 2, -2}) {
      const int threads = std::abs(code);
      auto make = [&] {
        const System a = loaded(1, true);
        System s = copy_as(a, Stepping::brute_force, a.params().integrator, a.params().dt, threads, code > 0);
        s.run(1);  // the first step prepares (forces at the start)
        return s;
      };
      auto shares = [&](System& s, int r) {
        if (threads == 1 || r > 0) return;
        const auto ps = s.particle_shares();  // each thread takes its own particles' pairs (periodic box)
        std::printf("  [shares of the particles and their pairs %.3f/%.3f]\n", ps[0], ps[1]);
      };
      const Timed t = time_variant(repeats, count, n, make, shares);
      std::printf("N = %d, the same particles by brute force (Gear restarted): %s %.4f simulated s per wall s "
                  "(min %.4f, max %.4f) ratio %.3f to activity-aware on 1 thread; state %016llx",
                  n, label(code), t.median(), t.speed.front(), t.speed.back(), t.median() / base,
                  static_cast<unsigned long long>(t.hash));
      if (threads > 1) std::printf("; %.0f%% of the steps by the team", t.team);
      std::printf("\n");
    }
    // Other schemes and steps from the same particles, activity-aware, for
    // as many simulated seconds as the default's `steps`.
    const double tc = PaperGas{}.tc;
    for (const Scheme& sc : schemes) {
      const double dt = tc / sc.k;
      const auto scheme_count = static_cast<std::uint64_t>(std::ceil(steps * (tc / 50.0) / dt));
      for (int code : {1, 2, -2}) {
        const int threads = std::abs(code);
        auto make = [&] {
          System s = copy_as(loaded(1, true), Stepping::activity, sc.kind, dt, threads, code > 0);
          s.run(1);  // the first step prepares (forces at the start)
          return s;
        };
        const Timed t = time_variant(repeats, scheme_count, n, make, nothing);
        std::printf("N = %d, the same particles by %s at dt = t_c/%g, activity-aware: %s %.4f simulated s per wall s "
                    "(min %.4f, max %.4f) ratio %.3f to gear/50 on 1 thread; awake %.1f%%; state %016llx\n",
                    n, short_name(sc.kind), sc.k, label(code), t.median(), t.speed.front(), t.speed.back(),
                    t.median() / base, 100.0 * t.awake, static_cast<unsigned long long>(t.hash));
      }
    }
    System s = loaded(1, true);
    const Census c = census(s);
    std::printf("contacts at t = %.1f s: %zu; chord [m] quantiles 0/0.1/0.5/0.9/0.99/1: %.2e %.2e %.2e %.2e %.2e %.2e; "
                "normal speed [m/s] median %.2e, largest %.2e\n",
                s.time(), c.chord.size(), quantile(c.chord, 0.0), quantile(c.chord, 0.1), quantile(c.chord, 0.5),
                quantile(c.chord, 0.9), quantile(c.chord, 0.99), quantile(c.chord, 1.0), quantile(c.normal_speed, 0.5),
                quantile(c.normal_speed, 1.0));
    const double soft_chord = PaperGas{}.aspect / 25.0;  // face-on: the long side [m]
    int stiff = 0;
    std::uint64_t onsets = 0;
    for (int k = 0; k < steps; ++k) {
      s.step();
      onsets += s.contact_stats().started;
      const Census ck = census(s);
      stiff += quantile(ck.chord, 1.0) > soft_chord;
    }
    std::printf("next %d steps: %d held a contact with chord > %.2f m (stiffer than 1/25 of face-on); %llu contacts "
                "began\n",
                steps, stiff, soft_chord, static_cast<unsigned long long>(onsets));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_lasting: %s\n", e.what());
    return 1;
  }
}
