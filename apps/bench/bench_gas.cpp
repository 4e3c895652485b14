// bench_gas: whole-run speed on the paper's gas, in particle-steps per second.
//
// The gas: N rectangles 1 x d at area fraction phi in a periodic square box,
// the area law with k_n = 400 N/m^2, Gear PC5, an areal density chosen so
// that a face-on collision lasts t_c (default 1e-3 s), dt = t_c / 50, random
// Gaussian velocities of 1 m/s per component. Variants switch one feature
// at a time (friction, rotation, boundary) to show what each costs.
//
// Usage: bench_gas [N] [steps] [repeats] [filter]   (defaults 3000 2000 5)
// filter: run only the baseline and the variants whose name contains it
// ("only:NAME": without the baseline).
// Prints one line per variant: median particle-steps/s over the repeats
// and the ratio to the first (baseline) variant measured in the same run.
// The "ceiling" variant runs two one-thread copies side by side and counts
// both: what the host's two vCPUs give to independent jobs, the bound for a
// team of 2 (on a shared host the two vCPUs may differ in speed by half).
// "2 threads" lets the System give each window of steps to the team or to
// one thread, whichever ran faster lately (SystemParams::threads.probe_every);
// "always the team" measures the team alone. "1 thread on CPU k" pins the
// baseline to each CPU the process may use in turn (Linux): on a shared host
// the vCPUs need not be equally fast, and the ratios of a team are then
// printed against the fastest CPU alone and against the ceiling.
#include "paper_gas.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#ifdef __linux__
#include <pthread.h>
#include <sched.h>
#endif

using namespace polydem;
using namespace polydem::bench;

namespace {

struct Variant {
  std::string name;
  bool friction = true, rotation = true, walls = false;
  int threads = 1;
  bool reorder = true;
  Stepping stepping = Stepping::brute_force;
  double gamma_n = 1.0;  // [1/s]
  bool balance = true;   // shares of a team follow the threads' speeds
  int copies = 1;        // > 1: that many one-thread runs side by side (the host's own ceiling for a team)
  bool choose = true;    // the team or one thread, window by window (false: always the team)
  int cpu = -1;          // >= 0: the (one-thread) run is pinned to this CPU
};

// The CPUs this process may run on (Linux; elsewhere none, and no pinned
// variants run).
std::vector<int> usable_cpus() {
  std::vector<int> cpus;
#ifdef __linux__
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
#endif
  return cpus;
}

// Pins the calling thread to one CPU for its lifetime, then gives it back
// the CPUs it had (no-op for cpu < 0 or off Linux).
class Pin {
 public:
  explicit Pin(int cpu) {
#ifdef __linux__
    if (cpu < 0) return;
    pinned_ = pthread_getaffinity_np(pthread_self(), sizeof(old_), &old_) == 0;
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    if (pinned_ && pthread_setaffinity_np(pthread_self(), sizeof(one), &one) != 0)
      throw std::runtime_error("cannot pin the benchmark to CPU " + std::to_string(cpu));
#else
    (void)cpu;
#endif
  }
  ~Pin() {
#ifdef __linux__
    if (pinned_) pthread_setaffinity_np(pthread_self(), sizeof(old_), &old_);
#endif
  }
  Pin(const Pin&) = delete;
  Pin& operator=(const Pin&) = delete;

 private:
#ifdef __linux__
  cpu_set_t old_{};
  bool pinned_ = false;
#endif
};

System make_gas(const Variant& v, int n) {
  PaperGas g;
  g.n = n;
  g.friction = v.friction;
  g.rotation = v.rotation;
  g.walls = v.walls;
  g.threads = v.threads;
  g.reorder = v.reorder;
  g.stepping = v.stepping;
  g.gamma_n = v.gamma_n;
  g.balance = v.balance;
  g.choose = v.choose;
  return make_paper_gas(g);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const int n = argc > 1 ? std::atoi(argv[1]) : 3000;
    const int steps = argc > 2 ? std::atoi(argv[2]) : 2000;
    const int repeats = argc > 3 ? std::atoi(argv[3]) : 5;
    const std::string filter = argc > 4 ? argv[4] : "";
    if (n < 2 || steps < 1 || repeats < 1) {
      std::fprintf(stderr, "usage: bench_gas [N >= 2] [steps >= 1] [repeats >= 1]\n");
      return 2;
    }
    const std::string ceiling_name = "2 threads' ceiling: 2 one-thread runs side by side";
    std::vector<Variant> variants{
        {"paper gas (1 thread)", true, true, false},
        {"frictionless", false, true, false},
        {"no rotation", true, false, false},
        {"frictionless, no rotation", false, false, false},
        {"walls instead of periodic", true, true, true},
        {"2 threads", true, true, false, 2},
        {"2 threads, equal shares", true, true, false, 2, true, Stepping::brute_force, 1.0, false},
        {"2 threads, always the team", true, true, false, 2, true, Stepping::brute_force, 1.0, true, 1, false},
        {ceiling_name, true, true, false, 1, true, Stepping::brute_force, 1.0, true, 2},
        {"no spatial reordering", true, true, false, 1, false},
        {"activity-aware", true, true, false, 1, true, Stepping::activity},
        {"activity-aware, strong damping", true, true, false, 1, true, Stepping::activity, 1e3},
    };
    const std::string pinned_prefix = "2 threads' context: 1 thread on CPU ";
    if (const std::vector<int> cpus = usable_cpus(); cpus.size() > 1) {
      auto at = std::find_if(variants.begin(), variants.end(), [&](const Variant& v) { return v.name == ceiling_name; }) + 1;
      for (int c : cpus) {
        Variant v{pinned_prefix + std::to_string(c)};
        v.cpu = c;
        at = variants.insert(at, v) + 1;
      }
    }
    std::map<std::string, double> medians;
    std::printf("N = %d rectangles 1 x 5, phi = 0.07, t_c = 1e-3 s, dt = 2e-5 s, %d steps x %d repeats\n", n, steps,
                repeats);
    double base = 0.0;
    for (const Variant& v : variants) {
      // "only:NAME" skips the baseline too (for profiling one variant).
      const bool only = filter.rfind("only:", 0) == 0;
      const std::string key = only ? filter.substr(5) : filter;
      if ((only || &v != &variants.front()) && v.name.find(key) == std::string::npos) continue;
      std::vector<double> rates;
      std::size_t contacts = 0;
      double awake = 0.0;
      std::uint64_t hash = 0;
      for (int r = 0; r < repeats; ++r) {
        System s = make_gas(v, n);
        s.step();  // set-up (first neighbour build, initial forces) outside the timing
        std::vector<System> others;
        for (int c = 1; c < v.copies; ++c) {
          others.push_back(make_gas(v, n));
          others.back().step();
        }
        const Pin pin(v.cpu);
        const auto t0 = std::chrono::steady_clock::now();
        {
          std::vector<std::jthread> side;  // the copies, each on a thread of its own
          for (System& o : others) side.emplace_back([&o, steps] { o.run(static_cast<std::uint64_t>(steps)); });
          s.run(static_cast<std::uint64_t>(steps));
        }  // joined: the rate counts the slowest copy
        const auto t1 = std::chrono::steady_clock::now();
        rates.push_back(double(n) * steps * v.copies / std::chrono::duration<double>(t1 - t0).count());
        contacts = s.contact_stats().contacts;
        awake = s.activity_stats().awake_steps / (double(n) * steps);
        if (v.stepping == Stepping::activity && r == 0) {
          const ActivityStats& a = s.activity_stats();
          std::printf("  [%s: wakes %llu, sleeps %llu, late %llu, skipped steps %llu, rebuilds %llu, gap bounds %llu]\n",
                      v.name.c_str(), (unsigned long long)a.wakes, (unsigned long long)a.sleeps,
                      (unsigned long long)a.late_wakes, (unsigned long long)a.skipped_steps,
                      (unsigned long long)a.rebuilds, (unsigned long long)a.bound_checks);
        }
        hash = state_hash(s);
        if (v.threads > 1 && v.stepping == Stepping::brute_force && r + 1 == repeats) {
          // The periodic box's threads take their own particles' pairs: the
          // pair shares (walled boxes only) stay equal and are not shown.
          const auto particles = s.particle_shares();
          std::printf("  [%s: shares of particles %.3f/%.3f at the end; %.0f%% of the steps by the team]\n",
                      v.name.c_str(), particles[0], particles.size() > 1 ? particles[1] : 0.0,
                      100.0 * s.team_use().team_fraction());
        }
      }
      std::sort(rates.begin(), rates.end());
      const double med = rates[rates.size() / 2];
      if (base == 0.0) base = med;
      medians[v.name] = med;
      std::printf("%-32s %10.3e particle-steps/s  ratio %7.3f  %8.3f simulated s per wall s  (min %.3e, max %.3e; %zu "
                  "contacts; awake %.4f; state %016llx)\n",
                  v.name.c_str(), med, med / base, med / n * 2e-5, rates.front(), rates.back(), contacts, awake,
                  static_cast<unsigned long long>(hash));
    }
    // A team against what the host gives: its fastest CPU alone and two
    // independent one-thread runs side by side.
    double fastest = 0.0, slowest = INFINITY;
    for (const auto& [name, rate] : medians)
      if (name.rfind(pinned_prefix, 0) == 0) {
        fastest = std::max(fastest, rate);
        slowest = std::min(slowest, rate);
      }
    const auto ceiling = medians.find(ceiling_name);
    if (fastest > 0.0 && ceiling != medians.end()) {
      std::printf("CPUs alone: slowest %.3e, fastest %.3e particle-steps/s (%.2fx); ceiling %.2fx the fastest\n", slowest,
                  fastest, fastest / slowest, ceiling->second / fastest);
      for (const char* team : {"2 threads", "2 threads, always the team"})
        if (const auto t = medians.find(team); t != medians.end())
          std::printf("%-32s %.3fx the fastest CPU alone, %.3fx the ceiling\n", team, t->second / fastest,
                      t->second / ceiling->second);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_gas: %s\n", e.what());
    return 1;
  }
  return 0;
}
