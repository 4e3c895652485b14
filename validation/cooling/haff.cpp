// Validation: Haff's law for a gas of smooth discs with constant restitution.
//
// N discs of diameter sigma = 1 m (areal density 1 kg/m^2), area fraction
// phi = 0.07, periodic box, linear spring-dashpot with e = 0.9 (and 0.8),
// no friction, collision time t_c = 0.005 s, much shorter than the mean free
// time (hard-disc limit). Kinetic theory of inelastic hard discs (Haff 1983;
// Brilliantov & Poschel, Kinetic Theory of Granular Gases, 2004): with
// T = <m v^2 / 2> per particle, the Enskog collision frequency per particle
// is omega = 2 sigma n g(sigma) sqrt(pi T / m), each collision removes
// (1 - e^2) T on average (the rate-weighted <g_n^2> is 4 T / m), and every
// collision involves two particles, so
//     dT/dt = -(omega / 2)(1 - e^2) T = -(1 - e^2) sigma n g(sigma) sqrt(pi/m) T^(3/2),
//     E(t) = E0 / (1 + t / tau)^2,  tau = 2 / [(1 - e^2) sigma n g(sigma) sqrt(pi T0 / m)],
// with the contact value of the pair correlation of hard discs from
// Henderson (1975): g(sigma) = (1 - 7 phi / 16) / (1 - phi)^2.
//
// The gas is first warmed up elastically for about 5 collisions per
// particle (paper section 3): random placement leaves the contact value of
// the pair correlation below its equilibrium value.
//
// The fit E(t) = E0 / (1 + t/tau)^beta uses GSL's nonlinear least squares
// (gsl_multifit_nlinear, trust region) on log E with standard errors from
// the covariance. Required: |beta - 2| <= 2 sigma_beta + 0.05 and tau within
// 5% of theory. Homogeneity is checked at the end: the variance of the
// particle counts in boxes of ~2 mean free paths must stay within 2x of
// the Poisson value, else the gas has left the homogeneous state and the
// scenario fails saying so.
//
// Usage: validate_haff [markdown-file [N]]
#include "cooling/haff_scenario.hpp"
#include "support/report.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace polydem;
using namespace polydem::validation;

int main(int argc, char** argv) {
  try {
    const int n = argc > 2 ? std::atoi(argv[2]) : 2000;
    Report rep("Haff's law: smooth discs, constant restitution, phi = 0.07 (fit with gsl_multifit_nlinear)",
               {"e", "quantity", "expected", "measured +- 1 sd", "rel. error", "tolerance", "wall [s]", "particle-steps"});
    for (double e : {0.9, 0.8}) {
      const HaffRun r = run_haff(n, e, 50.0);
      const DecayFit& f = r.fit;
      const bool homogeneous = r.fluct <= 2.0;
      const bool beta_ok = f.ok && homogeneous && std::abs(f.beta - 2.0) <= 2.0 * f.beta_err + 0.05;
      const bool tau_ok = f.ok && homogeneous && std::abs(f.tau / r.tau_theory - 1.0) <= 0.05;
      rep.row({fmt("%.1f", e), "beta", "2", fmt("%.4f", f.beta) + fmt(" +- %.4f", f.beta_err), fmt("%.2e", f.beta / 2 - 1),
               "2 sd + 0.05", fmt("%.1f", r.wall), fmt("%.3g", r.particle_steps)},
              beta_ok);
      rep.row({fmt("%.1f", e), "tau [s]", fmt("%.4f", r.tau_theory), fmt("%.4f", f.tau) + fmt(" +- %.4f", f.tau_err),
               fmt("%.2e", f.tau / r.tau_theory - 1), "5%", "-", "-"},
              tau_ok);
      rep.row({fmt("%.1f", e), "count variance / Poisson", "<= 2", fmt("%.3f", r.fluct),
               homogeneous ? "homogeneous" : "LEFT THE HOMOGENEOUS STATE", "2", "-", "-"},
              homogeneous);
      if (argc > 1) {
        const std::string stem = std::string(argv[1]).substr(0, std::string(argv[1]).size() - 3) + fmt("-e%.1f", e);
        rep.figure(plot_decay(stem, fmt("Haff, e = %.1f", e), {{"E(t)", &r.series, &r.fit}}),
                   fmt("e = %.1f: E(t) and the fit E0 / (1 + t/tau)^beta", e));
      }
    }
    rep.note("N = " + std::to_string(n) + " discs, dt = t_c / 50. The cost of other settings: validation.haff_cost (label slow).");
    rep.print();
    if (argc > 1) rep.write_markdown(argv[1]);
    std::printf("\n%s\n", rep.all_pass() ? "validation passed" : "VALIDATION FAILED");
    return rep.all_pass() ? 0 : 1;
  } catch (const std::exception& e) {
    std::printf("validate_haff: %s\nVALIDATION FAILED\n", e.what());
    return 1;
  }
}
