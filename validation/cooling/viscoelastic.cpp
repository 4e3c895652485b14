// Validation: the viscoelastic limit, E(t) ~ t^(-5/3).
//
// Smooth discs (diameter 1 m, areal density 1 kg/m^2, no friction, no
// rotation) at area fraction 0.07 in a periodic box with the viscoelastic
// Hertz law F = rho delta^(3/2) + (3/2) A rho delta^(1/2) d(delta)/dt
// (Brilliantov, Spahn, Hertzsch & Poschel 1996). Its restitution grows
// towards 1 as impacts slow down, 1 - e ~ C1 A alpha^(2/5) v^(1/5) with
// alpha = (3/2) rho / m_eff and C1 = 1.15344 (Schwager & Poschel 1998), so
// the energy lost per collision falls as T^(1/10) and
//     dT/dt ~ -T^(3/2) T^(1/10)  =>  T(t) = T0 / (1 + t / tau0)^(5/3)
// to first order in the dissipation (Brilliantov & Poschel, Kinetic Theory
// of Granular Gases, 2004, ch. 8; the argument does not depend on the
// dimension: the collision rate goes as sqrt(T) in 2D as in 3D).
//
// Parameters: at the initial thermal speed (10 m/s per component) a
// collision lasts about 0.01 s (Hertz) and loses about 10% of the normal
// energy (1 - e ~ 0.05 from the formula above), small enough for first-order
// theory and for the gas to stay homogeneous; dt = t_c / 50 at the fastest
// speeds expected. After an elastic warm-up (5 collisions per particle), the
// gas cools for about 25 crossover times.
//
// Fits (gsl_multifit_nlinear): E0 / (1 + t / tau)^beta over the whole run
// gives the crossover time tau, and the same form over the late part
// (t >= 2 tau) the late-time exponent. Required: |beta_late - 5/3| <= 2 sd +
// 0.05 (3%: the tolerance covers the second-order terms of the expansion in
// the dissipation, of relative size (1 - e) ~ 5% at the start and shrinking),
// and homogeneity at the end as in the Haff case. The run lasts about 25
// rough crossover times (E falls to about 1% of its start); over half as
// long the late exponent came out 1.589 +- 0.011, still 5% low.
//
// Usage: validate_viscoelastic [markdown-file]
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
using namespace polydem::validation;

int main(int argc, char** argv) {
  try {
    const int n = 1000;
    const double sigma = 1.0, phi = 0.07, areal = 1.0, sv = 10.0;
    const double m = areal * M_PI * 0.25 * sigma * sigma, meff = 0.5 * m;
    // Hertz constant for t_c = 0.01 s at an impact speed of sv:
    // t_c = 3.2145 (m_eff / rho)^(2/5) v^(-1/5).
    const double tc = 0.01, rho = meff / std::pow(tc * std::pow(sv, 0.2) / 3.2145, 2.5);
    const double alpha = 1.5 * rho / meff;
    const double one_minus_e = 0.05, v_typ = sv * std::sqrt(2.0);
    const double A = one_minus_e / (1.15344 * std::pow(alpha, 0.4) * std::pow(v_typ, 0.2));
    SystemParams sp;
    HertzLaw::Params hp;
    hp.rho = rho;
    hp.dissipation = 0.0;  // warm-up: elastic
    sp.contact.normal = hp;
    sp.rotation = false;
    sp.peak_speed = 5.0 * sv;
    sp.neighbours.skin = 1.0;
    sp.guards.interval = 5000;
    sp.guards.max_overlap_fraction = 0.5;  // rare fast pairs of a soft gas: deep but legitimate Hertz overlaps
    const double side = std::sqrt(n * 0.25 * M_PI * sigma * sigma / phi);
    sp.box = Box::periodic(side, side);
    System probe(sp);
    probe.add_shape(Disc(0.5 * sigma), areal);
    sp.dt = probe.step_advice().recommended_dt;
    System s(sp);
    s.add_shape(Disc(0.5 * sigma), areal);
    GasParams gp;
    gp.seed = 11;
    gp.velocity_sigma = sv;
    add_random_gas(s, std::vector<std::uint32_t>(static_cast<std::size_t>(n), 0), gp);
    while (2.0 * static_cast<double>(s.collisions()) / n < 5.0) s.step();
    // Cooling: the same particles, now dissipative.
    SystemParams cp = sp;
    std::get<HertzLaw::Params>(cp.contact.normal).dissipation = A;
    System c(cp);
    c.add_shape(Disc(0.5 * sigma), areal);
    for (std::size_t i = 0; i < s.particles().size(); ++i)
      c.add_particle(0, Pose(s.particles().x[i], s.particles().y[i], 0.0), Vec2(s.particles().vx[i], s.particles().vy[i]));

    // A rough crossover time, only to size the run (not a prediction):
    // energy loss per collision ~ 2 (1 - e) T, Enskog rate omega = 2 sigma n g sqrt(pi T / m).
    const double nd = n / (side * side), g_sigma = (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi));
    const double t0 = c.translational_energy() / n;
    const double omega0 = 2.0 * sigma * nd * g_sigma * std::sqrt(M_PI * t0 / m);
    const double tau_est = 0.75 / (omega0 * one_minus_e);
    const double t_end = 25.0 * tau_est;
    Series e_series;
    const auto start = std::chrono::steady_clock::now();
    const auto steps = static_cast<std::uint64_t>(t_end / cp.dt);
    const std::uint64_t every = std::max<std::uint64_t>(1, steps / 300);
    for (std::uint64_t k = 0; k <= steps; ++k) {
      if (k % every == 0) {
        e_series.t.push_back(c.time());
        e_series.y.push_back(c.translational_energy() / n);
      }
      c.step();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Homogeneity as in the Haff case.
    const double mfp = 1.0 / (2.0 * sigma * nd * g_sigma);
    const double fluct = count_variance_ratio(c, 2.0 * mfp);
    const bool homogeneous = fluct <= 2.0;

    const DecayFit full = fit_decay(e_series, tau_est, 5.0 / 3.0);
    const DecayFit late = fit_decay(e_series, full.ok ? full.tau : tau_est, 5.0 / 3.0, 2.0 * (full.ok ? full.tau : tau_est));
    const bool late_ok = late.ok && homogeneous && std::abs(late.beta - 5.0 / 3.0) <= 2.0 * late.beta_err + 0.05;
    Report rep("Viscoelastic discs: E(t) ~ t^(-5/3) (Hertz law with dissipation; fits with gsl_multifit_nlinear)",
               {"quantity", "expected", "measured +- 1 sd", "rel. error", "tolerance", "wall [s]", "particle-steps"});
    const std::string ps = fmt("%.3g", double(n) * static_cast<double>(steps));
    rep.row({"late exponent beta (t >= 2 tau)", "5/3", fmt("%.4f", late.beta) + fmt(" +- %.4f", late.beta_err),
             fmt("%.2e", late.beta / (5.0 / 3.0) - 1), "2 sd + 0.05", fmt("%.1f", wall), ps},
            late_ok);
    rep.row({"exponent beta, whole run", "5/3 (first order)", fmt("%.4f", full.beta) + fmt(" +- %.4f", full.beta_err),
             fmt("%.2e", full.beta / (5.0 / 3.0) - 1), "reported", "-", "-"},
            full.ok);
    rep.row({"crossover time tau [s]", "-", fmt("%.4g", full.tau) + fmt(" +- %.2g", full.tau_err), "-", "reported", "-", "-"},
            full.ok);
    rep.row({"E(t_end) / E(0)", "-", fmt("%.4g", e_series.y.back() / e_series.y.front()), "-", "-", "-", "-"}, true);
    rep.row({"count variance / Poisson", "<= 2", fmt("%.3f", fluct), homogeneous ? "homogeneous" : "LEFT THE HOMOGENEOUS STATE",
             "2", "-", "-"},
            homogeneous);
    rep.note(fmt("N = %d discs, phi = 0.07, ", n) + fmt("rho = %.4g N/m^1.5, ", rho) + fmt("A = %.3g s, ", A) +
             fmt("dt = %.3g s, ", cp.dt) + fmt("t_end = %.4g s.", t_end));
    if (argc > 1) {
      const std::string stem = std::string(argv[1]).substr(0, std::string(argv[1]).size() - 3);
      rep.figure(plot_decay(stem, "viscoelastic discs", {{"E(t) per particle [J]", &e_series, &late}}),
                 "E(t) with the late-time fit E0 / (1 + t/tau)^beta");
    }
    rep.print();
    if (argc > 1) rep.write_markdown(argv[1]);
    std::printf("\n%s\n", rep.all_pass() ? "validation passed" : "VALIDATION FAILED");
    return rep.all_pass() ? 0 : 1;
  } catch (const std::exception& e) {
    std::printf("validate_viscoelastic: %s\nVALIDATION FAILED\n", e.what());
    return 1;
  }
}
