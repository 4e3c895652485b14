// Validation: oblique impacts of frictional discs against the Coulomb limit.
//
// Two equal discs (radius 0.5 m, areal density 1 kg/m^2) meet with normal
// relative speed v_n = 1 m/s and tangential contact-point speed u_t =
// v_n tan(psi), without spin. Linear spring-dashpot normal law (clamped at
// zero, so that the normal impulse is the integral of |F_N|), Cundall-Strack
// friction with mu = 0.2 and no tangential damping. If the contact slides
// throughout, the tangential impulse is mu times the normal one, and rigid-
// body impulse balance gives (Walton 1993; Foerster et al. 1994)
//     e_t = -u_t'/u_t = -1 + mu (1 + e_n) (1 + 1/kappa) / tan(psi),
// kappa = I / (m r^2) = 1/2 for discs, with e_n the normal restitution
// measured in the same run. Sliding throughout needs
// tan(psi) > mu (1 + e_n)(1 + 1/kappa) (~1.1 here); below it the contact
// sticks at some point. Since the tangential impulse can never exceed mu
// times the normal one, the formula is an upper bound on e_t in every
// regime, reached when the contact slides throughout; and e_t >= -1.
// The theory is that of rigid bodies, so both springs are made stiff: the
// normal one (t_c ~ 20 us) so that the bodies barely move during contact,
// the tangential one (k_t = 100 x 2/7 k_n) so that the spring loads up to
// the Coulomb cap in a negligible part of the contact. With the preset-like
// k_t = 2/7 k_n the spring sticks for the first ~mu F_N / (k_t u_t) of the
// contact and e_t lies up to 7e-3 below the line at tan psi = 2, the same at
// any dt: a property of the Cundall-Strack model, not an error.
//
// Required: |e_t - formula| <= 2e-3 in the sliding regime (2 <= tan psi
// <= 10), 5e-3 at tan psi = 20 (the contact lasts long enough there for the
// normal to turn by u_t t_c / 2r, visible as a lower e_n);
// -1 <= e_t <= formula + 2e-3 in the sticking regime; in every case the
// total kinetic energy must not grow (E_T/E_T0 <= 1).
//
// Usage: validate_restitution_oblique [markdown-file]
#include "polydem/simulation/impact.hpp"
#include "support/report.hpp"

#include <cmath>
#include <cstdio>
#include <string>

using namespace polydem;
using polydem::validation::fmt;
using polydem::validation::Report;

int main(int argc, char** argv) {
  const double r = 0.5, rho = 1.0, m = rho * M_PI * r * r, meff = 0.5 * m;
  const double k = 1e10, mu = 0.2, kappa = 0.5;  // stiff: short contacts, as the impulse theory assumes
  const double w0 = std::sqrt(k / meff), gamma = 0.3 * w0;
  const double tc = M_PI / std::sqrt(w0 * w0 - 0.25 * gamma * gamma);
  Report rep("oblique disc impacts: tangential restitution against the Coulomb limit (mu = 0.2)",
             {"tan psi", "regime", "e_n", "e_t", "e_t sliding formula", "deviation", "E_T/E_T0", "tolerance"});
  for (double tanpsi : {0.1, 0.3, 0.6, 1.0, 2.0, 3.0, 5.0, 10.0, 20.0}) {
    ImpactSetup s;
    LinearDepthLaw::Params lp;
    lp.k_n = k;
    lp.gamma_n = gamma;
    lp.clamp_repulsive = true;
    s.params.contact.normal = lp;
    s.params.contact.tangential = CundallStrack::Params{100.0 * 2.0 / 7.0 * k, 0.0, mu};
    s.params.integrator = IntegratorKind::velocity_verlet;
    s.params.dt = tc / 2000.0 * 1.0137;
    s.params.guards.interval = 0;
    s.shape_a = Disc(r);
    s.shape_b = Disc(r);
    s.density = rho;
    const double vn = 1.0, ut = vn * tanpsi;
    s.pose_a = Pose(0, 0, 0);
    s.pose_b = Pose(0, 2 * r + 1e-4, 0);
    s.velocity_a = Vec2(-0.5 * ut, 0.5 * vn);
    s.velocity_b = Vec2(0.5 * ut, -0.5 * vn);
    s.time_limit = 10 * tc;
    const ImpactResult res = simulate_impact(s);
    const double line = -1.0 + mu * (1.0 + res.e_n) * (1.0 + 1.0 / kappa) / tanpsi;
    const bool sliding = tanpsi >= 2.0;
    bool ok = res.outcome == ImpactOutcome::rebound && res.energy_ratio <= 1.0 + 1e-12;
    const double tol = tanpsi > 10.0 ? 5e-3 : 2e-3;
    if (sliding) ok = ok && std::abs(res.e_t - line) <= tol;
    else ok = ok && res.e_t >= -1.0 - 1e-9 && res.e_t <= line + 2e-3;
    rep.row({fmt("%.1f", tanpsi), sliding ? "sliding" : "sticks", fmt("%.6f", res.e_n), fmt("%.6f", res.e_t),
             fmt("%.6f", line), fmt("%.2e", res.e_t - line), fmt("%.6f", res.energy_ratio),
             sliding ? fmt("%.0e", tol) : "-1 <= e_t <= formula"},
            ok);
  }
  rep.print();
  if (argc > 1) rep.write_markdown(argv[1]);
  std::printf("\n%s\n", rep.all_pass() ? "validation passed" : "VALIDATION FAILED");
  return rep.all_pass() ? 0 : 1;
}
