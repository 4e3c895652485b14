// Validation: activity-aware stepping against brute force on the paper's
// gas (rectangles 1 x 5, the `paper` preset, area fraction 0.07, periodic),
// reduced to N = 500 and 12 s, at gamma_N = 1 and 1e3 1/s, four seeds
// each. For E(t)/E0, R(t)/R0, the number of clusters and the largest
// cluster (the paper's rule: overlap area above 1e-6 m^2), sampled at five
// times, the seed mean of activity-aware stepping must agree with brute
// force's within three standard errors of the difference (seed-to-seed
// spread of both, added in quadrature) plus 1e-9 of the value. Both runs of
// a seed start from the same state and differ by round-off grown through the
// collisions, so the paired difference (reported) is far smaller; the check
// holds whichever way the runs drift apart. No sleeper may be woken already
// touching (late wakes), and the wall times give the speed-up.
//
// Usage: validate_activity [markdown-file]
#include "polydem/observe/clusters.hpp"
#include "polydem/observe/contacts.hpp"
#include "polydem/scene/scene.hpp"
#include "support/report.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace polydem;
using namespace polydem::validation;

namespace {

constexpr int kSeeds = 4;
const std::vector<double> kTimes{0.75, 1.5, 3.0, 6.0, 12.0};
const char* kQuantities[] = {"E/E0", "R/R0", "clusters", "largest cluster"};

struct Run {
  std::vector<std::array<double, 4>> at;  // per sample time: the four quantities
  double wall = 0.0;
  double awake_share = 1.0;
  std::uint64_t late = 0, steps = 0;
};

Run run(double gamma, std::uint64_t seed, Stepping stepping) {
  Scene scene;
  scene.species[0].aspect = 5.0;
  scene.n = 500;
  scene.gamma_n = gamma;
  scene.seed = seed;
  scene.stepping = stepping;
  System s = build_system(scene);
  const double e0 = s.translational_energy(), r0 = s.rotational_energy();
  Run out;
  const auto start = std::chrono::steady_clock::now();
  for (const double t : kTimes) {
    const double dt = s.params().dt;
    const double left = std::ceil((t - 0.5 * dt - s.time()) / dt);
    if (left > 1.0) s.run(static_cast<std::uint64_t>(left) - 1);
    while (s.time() < t - 0.5 * dt) s.step();
    const Clusters c = find_clusters(s.particles().size(), find_contacts(s));
    out.at.push_back({s.translational_energy() / e0, s.rotational_energy() / r0, double(c.multi()), double(c.largest)});
  }
  out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.steps = s.steps();
  out.late = s.activity_stats().late_wakes;
  if (stepping == Stepping::activity)
    out.awake_share = s.activity_stats().awake_steps / (double(s.steps()) * double(s.particles().size()));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    Report rep("Activity-aware stepping against brute force, the paper's gas reduced (N = 500, 12 s, 4 seeds)",
               {"gamma_N [1/s]", "t [s]", "quantity", "brute force (mean +- se)", "activity-aware (mean +- se)",
                "difference", "tolerance (3 se + 1e-9)", "largest paired difference"});
    Report cost("Activity-aware stepping: cost", {"gamma_N [1/s]", "brute force wall [s]", "activity-aware wall [s]",
                                                  "speed-up", "particle-steps integrated", "late wakes", "particle-steps"});
    for (const double gamma : {1.0, 1e3}) {
      std::vector<Run> brute, active;
      for (int k = 0; k < kSeeds; ++k) {
        brute.push_back(run(gamma, 11 + k, Stepping::brute_force));
        active.push_back(run(gamma, 11 + k, Stepping::activity));
      }
      for (std::size_t t = 0; t < kTimes.size(); ++t)
        for (std::size_t q = 0; q < 4; ++q) {
          auto stats = [&](const std::vector<Run>& runs, double& mean, double& se) {
            mean = 0.0;
            for (const Run& r : runs) mean += r.at[t][q] / kSeeds;
            double var = 0.0;
            for (const Run& r : runs) var += (r.at[t][q] - mean) * (r.at[t][q] - mean) / (kSeeds - 1);
            se = std::sqrt(var / kSeeds);
          };
          double mb, sb, ma, sa, paired = 0.0;
          stats(brute, mb, sb);
          stats(active, ma, sa);
          for (int k = 0; k < kSeeds; ++k) paired = std::max(paired, std::abs(brute[k].at[t][q] - active[k].at[t][q]));
          const double diff = ma - mb, tol = 3.0 * std::hypot(sa, sb) + 1e-9 * std::abs(mb);
          const char* f = q < 2 ? "%.6f" : "%.2f";
          rep.row({fmt("%g", gamma), fmt("%g", kTimes[t]), kQuantities[q], fmt(f, mb) + " +- " + fmt("%.2g", sb),
                   fmt(f, ma) + " +- " + fmt("%.2g", sa), fmt("%.3g", diff), fmt("%.3g", tol), fmt("%.3g", paired)},
                  std::isfinite(diff) && std::abs(diff) <= tol);
        }
      double wb = 0.0, wa = 0.0, share = 0.0;
      std::uint64_t late = 0, steps = 0;
      for (int k = 0; k < kSeeds; ++k) {
        wb += brute[k].wall;
        wa += active[k].wall;
        share += active[k].awake_share / kSeeds;
        late += active[k].late;
        steps += active[k].steps * 500;
      }
      cost.row({fmt("%g", gamma), fmt("%.1f", wb), fmt("%.1f", wa), fmt("%.1f", wb / wa), fmt("%.2f%%", 100.0 * share),
                std::to_string(late), fmt("%.3g", double(steps))},
               late == 0);
    }
    rep.print();
    cost.print();
    if (argc > 1) {
      rep.note("Each seed's two runs start from the same state; the tolerance is statistical (the spread over seeds), "
               "the paired difference shows how far round-off has grown by then.");
      rep.write_markdown(argv[1]);
      cost.write_markdown(std::string(argv[1]).substr(0, std::string(argv[1]).size() - 3) + "-cost.md");
    }
    return rep.all_pass() && cost.all_pass() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "validate_activity: %s\n", e.what());
    return 1;
  }
}
