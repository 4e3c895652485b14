// Validation cost study (label slow): the Haff scenario (haff_scenario.hpp)
// at several N and time steps (10 to 200 steps per collision), e = 0.9, with
// the error in beta and tau against the wall time of each run. The table
// answers which setting gives a 1% answer cheapest; an error is the
// deviation from Haff's beta = 2 and from the Enskog-Henderson tau, each
// with the fit's standard error beside it (a finite gas scatters: the
// errors below ~1% are at the statistical floor of one run).
//
// Usage: validate_haff_cost [markdown-file]
#include "cooling/haff_scenario.hpp"
#include "support/report.hpp"

#include <cmath>
#include <cstdio>
#include <string>

using namespace polydem;
using namespace polydem::validation;

int main(int argc, char** argv) {
  try {
    Report rep("Haff's law, e = 0.9: error against run time (N, steps per collision)",
               {"N", "steps / collision", "beta +- 1 sd", "|beta - 2| / 2", "tau / tau_EH - 1", "wall [s]", "particle-steps",
                "1% on both"});
    for (int n : {500, 1000, 2000, 4000})
      for (double spc : {10.0, 25.0, 50.0, 100.0, 200.0}) {
        if (n * spc > 2000 * 100.0 + 1) continue;  // the largest settings are not worth their hours
        const HaffRun r = run_haff(n, 0.9, spc);
        const double eb = std::abs(r.fit.beta / 2.0 - 1.0), et = r.fit.tau / r.tau_theory - 1.0;
        const bool one_percent = eb <= 0.01 && std::abs(et) <= 0.01;
        rep.row({std::to_string(n), fmt("%.0f", spc), fmt("%.4f", r.fit.beta) + fmt(" +- %.4f", r.fit.beta_err), fmt("%.2e", eb),
                 fmt("%+.2e", et), fmt("%.1f", r.wall), fmt("%.3g", r.particle_steps), one_percent ? "yes" : "no"},
                r.fit.ok);
        std::printf("N = %d, %g steps per collision: beta %.4f, tau error %+.3e, %.1f s\n", n, spc, r.fit.beta, et, r.wall);
        std::fflush(stdout);
      }
    rep.print();
    if (argc > 1) rep.write_markdown(argv[1]);
    std::printf("\n%s\n", rep.all_pass() ? "validation passed" : "VALIDATION FAILED");
    return rep.all_pass() ? 0 : 1;
  } catch (const std::exception& e) {
    std::printf("validate_haff_cost: %s\nVALIDATION FAILED\n", e.what());
    return 1;
  }
}
