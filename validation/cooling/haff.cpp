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
// Usage: validate_haff [markdown-file]
#include "polydem/simulation/initial_state.hpp"
#include "polydem/simulation/system.hpp"
#include "support/decay_fit.hpp"
#include "support/homogeneity.hpp"
#include "support/report.hpp"


#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace polydem;
using polydem::validation::fmt;
using polydem::validation::Report;
using namespace polydem::validation;

namespace {

}  // namespace

int run(int argc, char** argv);

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::printf("validate_haff: %s\nVALIDATION FAILED\n", e.what());
    return 1;
  }
}

int run(int argc, char** argv) {
  const int n = argc > 2 ? std::atoi(argv[2]) : 2000;
  const double sigma = 1.0, phi = 0.07, rho = 1.0, tc = 0.005, sv = 10.0;
  const double m = rho * M_PI * 0.25 * sigma * sigma, meff = 0.5 * m;
  const double g_sigma = (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi));
  Report rep("Haff's law: smooth discs, constant restitution, phi = 0.07 (fit with gsl_multifit_nlinear)",
             {"e", "quantity", "expected", "measured +- 1 sd", "rel. error", "tolerance", "wall [s]", "particle-steps"});
  bool all_ok = true;
  for (double e : {0.9, 0.8}) {
    // Linear law with collision time t_c and restitution e (closed form).
    const double g = -2.0 * std::log(e) / tc;
    const double w0sq = (M_PI / tc) * (M_PI / tc) + 0.25 * g * g;
    SystemParams sp;
    LinearDepthLaw::Params lp;
    lp.k_n = meff * w0sq;
    lp.gamma_n = g;
    sp.contact.normal = lp;
    sp.rotation = false;  // smooth discs: no torque, no angular work
    sp.dt = tc / 50.0;
    sp.skin = 1.0;
    sp.guard_interval = 5000;
    const double side = std::sqrt(n * 0.25 * M_PI * sigma * sigma / phi);
    sp.box = Box::periodic(side, side);
    // Warm-up (paper section 3): random placement leaves the pair
    // correlation at contact below its equilibrium value, so the gas first
    // runs elastically for about 5 collisions per particle.
    const double nd = n / (side * side);
    SystemParams warm_params = sp;
    std::get<LinearDepthLaw::Params>(warm_params.contact.normal).gamma_n = 0.0;
    System warm(warm_params);
    warm.add_shape(Disc(0.5 * sigma), rho);
    GasParams gp;
    gp.seed = 7;
    gp.velocity_sigma = sv;
    add_random_gas(warm, std::vector<std::uint32_t>(static_cast<std::size_t>(n), 0), gp);
    const double omega0 = 2.0 * sigma * nd * g_sigma * std::sqrt(M_PI * (warm.translational_energy() / n) / m);
    warm.run(static_cast<std::uint64_t>(5.0 / omega0 / sp.dt));
    System s(sp);
    s.add_shape(Disc(0.5 * sigma), rho);
    for (std::size_t i = 0; i < warm.particles().size(); ++i) {
      const Particles& w = warm.particles();
      s.add_particle(0, Pose(w.x[i], w.y[i], 0.0), Vec2(w.vx[i], w.vy[i]), 0.0);
    }
    const double t0 = s.translational_energy() / n;  // T0 = <m v^2/2>
    const double tau = 2.0 / ((1.0 - e * e) * sigma * nd * g_sigma * std::sqrt(M_PI * t0 / m));
    const double t_end = 5.0 * tau;
    Series d;
    const auto start = std::chrono::steady_clock::now();
    const auto steps = static_cast<std::uint64_t>(t_end / sp.dt);
    const std::uint64_t every = std::max<std::uint64_t>(1, steps / 200);
    for (std::uint64_t k = 0; k <= steps; ++k) {
      if (k % every == 0) {
        d.t.push_back(s.time());
        d.y.push_back(s.translational_energy());
      }
      s.step();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Homogeneity: counts in boxes of ~2 mean free paths against Poisson
    // (15 x 15 boxes here, so the ratio itself scatters by only ~10%).
    const double mfp = 1.0 / (2.0 * sigma * nd * g_sigma);
    const double fluct = count_variance_ratio(s, 2.0 * mfp);
    const bool homogeneous = fluct <= 2.0;
    const DecayFit f = fit_decay(d, tau, 2.0);
    const bool beta_ok = f.ok && homogeneous && std::abs(f.beta - 2.0) <= 2.0 * f.beta_err + 0.05;
    const bool tau_ok = f.ok && homogeneous && std::abs(f.tau / tau - 1.0) <= 0.05;
    const std::string ps = fmt("%.3g", double(n) * steps);
    rep.row({fmt("%.1f", e), "beta", "2", fmt("%.4f", f.beta) + fmt(" +- %.4f", f.beta_err), fmt("%.2e", f.beta / 2 - 1),
             "2 sd + 0.05", fmt("%.1f", wall), ps},
            beta_ok);
    rep.row({fmt("%.1f", e), "tau [s]", fmt("%.4f", tau), fmt("%.4f", f.tau) + fmt(" +- %.4f", f.tau_err),
             fmt("%.2e", f.tau / tau - 1), "5%", "-", "-"},
            tau_ok);
    rep.row({fmt("%.1f", e), "count variance / Poisson", "<= 2", fmt("%.3f", fluct),
             homogeneous ? "homogeneous" : "LEFT THE HOMOGENEOUS STATE", "2", "-", "-"},
            homogeneous);
    all_ok = all_ok && beta_ok && tau_ok && homogeneous;
    if (argc > 1) {
      const std::string stem = std::string(argv[1]).substr(0, std::string(argv[1]).size() - 3) + fmt("-e%.1f", e);
      rep.figure(plot_decay(stem, fmt("Haff, e = %.1f", e), {{"E(t)", &d, &f}}),
                 fmt("e = %.1f: E(t) and the fit E0 / (1 + t/tau)^beta", e));
    }
  }
  rep.print();
  if (argc > 1) rep.write_markdown(argv[1]);
  std::printf("\n%s\n", all_ok ? "validation passed" : "VALIDATION FAILED");
  return all_ok ? 0 : 1;
}
