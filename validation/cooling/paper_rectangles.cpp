// Validation, reported (scenario 4 of the cooling validation): the paper's
// rectangles, d = 1 and 5, gamma_N = 1 and 1e3 1/s, with the `paper`
// preset, at the paper's area fraction 0.07 in a periodic box, N and the
// end time reduced to fit the CI budget (N = 300, 40 s instead of 3000
// particles and ~1000 s). The exponents of E(t) and R(t), fitted as power
// laws over the last decade (least squares of log E on log t, gsl_fit_linear),
// are printed next to the paper's (section 3: E ~ t^-5/3 at weak and
// ~ t^-1.2 at strong damping, R ~ t^-2 for every shape and damping). They
// are not required to match here: the runs are far shorter than the
// paper's, and at gamma_N = 1 1/s the gas has barely cooled by 40 s (a
// face-on collision then loses 0.12% of its energy). The reproduction
// issue does the full study. A row fails only if a fit is undefined.
//
// Usage: validate_paper_rectangles [markdown-file]
#include "polydem/scene/scene.hpp"
#include "support/decay_fit.hpp"
#include "support/report.hpp"

#include <gsl/gsl_fit.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace polydem;
using namespace polydem::validation;

namespace {

struct Slope {
  double value = NAN, error = NAN;
};

Slope loglog_slope(const Series& s, double t0, double t1) {
  std::vector<double> x, y;
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.t[k] >= t0 && s.t[k] <= t1 && s.y[k] > 0.0) {
      x.push_back(std::log(s.t[k]));
      y.push_back(std::log(s.y[k]));
    }
  Slope r;
  if (x.size() < 4) return r;
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  r.value = c1;
  r.error = std::sqrt(cov11);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    Report rep("The paper's rectangles, reduced (N = 300, 40 s): fitted exponents beside the paper's (reported)",
               {"d", "gamma_N [1/s]", "quantity", "paper", "measured +- 1 sd", "E/E0, R/R0 at the end", "wall [s]",
                "particle-steps"});
    const std::string stem = argc > 1 ? std::string(argv[1]).substr(0, std::string(argv[1]).size() - 3) : "";
    const double t_end = 40.0;
    for (const double d : {1.0, 5.0})
      for (const double gamma : {1.0, 1e3}) {
        Scene scene;
        scene.species[0].aspect = d;
        scene.n = 300;
        scene.gamma_n = gamma;
        scene.seed = 3;
        System s = build_system(scene);
        const double e0 = s.translational_energy(), r0 = s.rotational_energy();
        Series e, r;
        const double t_first = 0.04;
        const int samples = 40;
        const auto start = std::chrono::steady_clock::now();
        for (int k = 0; k < samples; ++k) {
          const double t = t_first * std::pow(t_end / t_first, k / (samples - 1.0));
          while (s.time() < t - 0.5 * s.params().dt) s.step();
          e.t.push_back(s.time());
          e.y.push_back(s.translational_energy() / e0);
          r.t.push_back(s.time());
          r.y.push_back(s.rotational_energy() / r0);
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const Slope se = loglog_slope(e, 0.1 * t_end, t_end), sr = loglog_slope(r, 0.1 * t_end, t_end);
        const bool weak = gamma < 10.0;
        const std::string ends = fmt("%.3g", e.y.back()) + fmt(", %.3g", r.y.back());
        const std::string ps = fmt("%.3g", double(scene.n) * static_cast<double>(s.steps()));
        rep.row({fmt("%g", d), fmt("%g", gamma), "E exponent, last decade", weak ? "-5/3" : "about -1.2",
                 fmt("%.3f", se.value) + fmt(" +- %.3f", se.error), ends, fmt("%.1f", wall), ps},
                std::isfinite(se.value));
        rep.row({fmt("%g", d), fmt("%g", gamma), "R exponent, last decade", "-2", fmt("%.3f", sr.value) + fmt(" +- %.3f", sr.error),
                 "-", "-", "-"},
                std::isfinite(sr.value));
        if (!stem.empty())
          rep.figure(plot_decay(stem + fmt("-d%g", d) + fmt("-gamma%g", gamma), fmt("rectangles 1 x %g, ", d) + fmt("gamma_N = %g 1/s", gamma),
                                {{"E/E0", &e, nullptr}, {"R/R0", &r, nullptr}}),
                     fmt("d = %g, ", d) + fmt("gamma_N = %g 1/s: E/E0 and R/R0", gamma));
      }
    rep.note("Reported, not required: see the header of validation/cooling/paper_rectangles.cpp.");
    rep.print();
    if (argc > 1) rep.write_markdown(argv[1]);
    std::printf("\n%s\n", rep.all_pass() ? "validation passed" : "VALIDATION FAILED");
    return rep.all_pass() ? 0 : 1;
  } catch (const std::exception& e) {
    std::printf("validate_paper_rectangles: %s\nVALIDATION FAILED\n", e.what());
    return 1;
  }
}
