// Validation: symmetric vertex-into-face impact against a high-accuracy
// reference solution computed with GSL.
//
// A unit square turned 45 degrees falls with its vertex onto the middle of a
// 1 x 5 rectangle's long face (paper preset). The overlap is a right
// isosceles triangle of height delta, area delta^2, and the impact is central
// (no torque), so during contact
//     m_eff delta'' = -k_n delta^2 - m_eff gamma delta',
// a nonlinear oscillator. The reference integrates it with GSL's odeiv2
// (Prince-Dormand 8(9), absolute and relative tolerance 1e-13) from
// delta = 0, delta' = v, and locates the end of contact (delta back to 0) by
// bisection on restarted integrations. Because the restoring force vanishes
// as delta^2 while the damping vanishes as delta', a strongly damped vertex
// contact may never end: near the end m_eff gamma delta' ~ -k_n delta^2, so
// delta ~ 1/t creeps to zero without reaching it. The reference calls an
// impact "captured" when it is still in contact after a long horizon (200
// undamped contact times), and the
// threshold damping gamma*(v) where capture begins is found by bisection.
// (The reference was cross-checked against a plain RK4 integration to 1e-10.)
// The problem is scale-invariant: with T = (m_eff / (k_n v))^(1/3) it reads
// x'' = -x^2 - gamma T x', so gamma* grows as v^(1/3) and e depends on
// gamma / gamma* alone; the table shows both.
//
// polydem (velocity Verlet, contact ends landed on step boundaries with
// both one-sided limits of the damping jump in place, see impact.hpp) must
// match e_n and the contact time to 1e-6 relative at 2e4 steps per undamped
// contact time, from no damping up to 0.9 gamma*, and report capture above
// gamma*. Run again at 2e3 steps, the observed order of convergence of e_n
// must be at least 1.8 (second order: the jump no longer costs an order).
//
// Usage: validate_restitution_vertex [markdown-file]
#include "polydem/geometry/shapes.hpp"
#include "polydem/simulation/impact.hpp"
#include "polydem/simulation/presets.hpp"
#include "support/report.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <cmath>
#include <cstdio>
#include <string>

using namespace polydem;
using polydem::validation::fmt;
using polydem::validation::Report;

namespace {

struct Oscillator {
  double k_over_m;  // k_n / m_eff
  double gamma;
};

int rhs(double, const double y[], double f[], void* p) {
  const auto* o = static_cast<const Oscillator*>(p);
  f[0] = y[1];
  f[1] = -o->k_over_m * y[0] * y[0] - o->gamma * y[1];
  return GSL_SUCCESS;
}

struct Reference {
  bool captured = false;
  double e = 0.0;         // -delta'(end) / v
  double duration = 0.0;  // [s]
};

// Integrates from (t, y) to t + h with a fresh driver (tight tolerances).
void advance(const Oscillator& o, double y[2], double h) {
  gsl_odeiv2_system sys{rhs, nullptr, 2, const_cast<Oscillator*>(&o)};
  gsl_odeiv2_driver* d = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-3 * h, 1e-13, 1e-13);
  double t = 0.0;
  gsl_odeiv2_driver_apply(d, &t, h, y);
  gsl_odeiv2_driver_free(d);
}

Reference reference(const Oscillator& o, double v, double horizon) {
  // Scan in steps of a small fraction of the undamped contact time, then
  // bisect the step in which delta changes sign.
  const double dmax = std::cbrt(1.5 * v * v / o.k_over_m);
  const double h = 5e-3 * dmax / v;
  double y[2] = {0.0, v}, t = 0.0;
  // The first step leaves delta = 0 at once (delta' = v > 0).
  while (t < horizon) {
    double z[2] = {y[0], y[1]};
    advance(o, z, h);
    if (z[0] <= 0.0 && t > 0.0) {
      double lo = 0.0, hi = h;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        double w[2] = {y[0], y[1]};
        advance(o, w, mid);
        (w[0] > 0.0 ? lo : hi) = mid;
      }
      double w[2] = {y[0], y[1]};
      advance(o, w, 0.5 * (lo + hi));
      return {false, -w[1] / v, t + 0.5 * (lo + hi)};
    }
    y[0] = z[0];
    y[1] = z[1];
    t += h;
  }
  return {true, 0.0, horizon};
}

ImpactResult simulate(double gamma, double v, double dt, double limit) {
  ImpactSetup s;
  AreaLaw::Params a;
  a.gamma_n = gamma;
  s.params.contact.normal = a;
  s.params.integrator = IntegratorKind::velocity_verlet;
  s.params.dt = dt;
  s.params.guard_interval = 0;
  s.params.allow_unstable_dt = true;
  s.shape_a = paper_rectangle(5.0);
  s.shape_b = rectangle(1.0, 1.0);
  s.density = paper::areal_density();
  const double gap = 2.0 * v * dt * 37.3;  // a few dozen steps of free flight, generic phase
  s.pose_a = Pose(0, 0, 0);
  s.pose_b = Pose(0, 0.5 + std::sqrt(0.5) + gap, M_PI / 4);
  const double ma = 5.0 * s.density, mb = 1.0 * s.density;
  // Relative speed v, zero total momentum.
  s.velocity_a = Vec2(0, v * mb / (ma + mb));
  s.velocity_b = Vec2(0, -v * ma / (ma + mb));
  s.time_limit = limit + 2.0 * gap / v;
  return simulate_impact(s);
}

}  // namespace

int main(int argc, char** argv) {
  gsl_set_error_handler_off();
  const double rho = paper::areal_density();
  const double ma = 5.0 * rho, mb = 1.0 * rho, meff = ma * mb / (ma + mb);
  bool ok = true;

  Report thr("vertex-into-face: damping gamma*(v) above which the contact never ends (GSL reference)",
             {"v [m/s]", "undamped t_c [s]", "gamma* [1/s]", "e just below", "result of polydem at 1.1 gamma*"});
  Report cmp("vertex-into-face: polydem (Verlet, 2e4 steps per contact) against the GSL reference",
             {"v [m/s]", "gamma / gamma*", "gamma [1/s]", "e reference", "e polydem", "rel. error", "t_c rel. error",
              "tolerance", "rel. error at 2e3 steps", "order", "wall [s]"});
  for (double v : {1e-2, 1e-1, 1.0, 10.0}) {
    const Oscillator elastic{paper::k_n / meff, 0.0};
    const Reference r0 = reference(elastic, v, 1e9);
    const double tc0 = r0.duration, horizon = 50.0 * tc0;
    // Bisection on gamma for the onset of capture (log scale).
    double lo = 0.0, hi = 1.0 / tc0;
    while (!reference({elastic.k_over_m, hi}, v, horizon).captured) hi *= 2.0;
    lo = 0.5 * hi;
    for (int it = 0; it < 20; ++it) {  // gamma* to a relative 1e-6
      const double mid = std::sqrt(lo * hi);
      (reference({elastic.k_over_m, mid}, v, horizon).captured ? hi : lo) = mid;
    }
    const double gstar = std::sqrt(lo * hi);
    const ImpactResult above = simulate(1.1 * gstar, v, tc0 / 2e4, horizon);
    const bool cap_ok = above.outcome == ImpactOutcome::captured;
    thr.row({fmt("%g", v), fmt("%.4g", tc0), fmt("%.5g", gstar), fmt("%.3g", reference({elastic.k_over_m, lo}, v, horizon).e),
             std::string(to_string(above.outcome))},
            cap_ok);
    for (double frac : {0.0, 0.1, 0.3, 0.6, 0.9}) {
      const double g = frac * gstar;
      const Reference ref = reference({elastic.k_over_m, g}, v, horizon);
      const ImpactResult r = simulate(g, v, ref.duration / 2e4, horizon);
      const ImpactResult coarse = simulate(g, v, ref.duration / 2e3, horizon);
      const double err = r.e_n / ref.e - 1, terr = r.duration / ref.duration - 1;
      const double err_coarse = coarse.e_n / ref.e - 1;
      // The order is only measurable above round-off (undamped: both errors ~1e-12).
      const bool measurable = std::abs(err) > 1e-11;
      const double order = measurable ? std::log10(std::abs(err_coarse / err)) : NAN;
      const double tol = 1e-6;
      const bool pass = !ref.captured && r.outcome == ImpactOutcome::rebound &&
                        coarse.outcome == ImpactOutcome::rebound && std::abs(err) <= tol && std::abs(terr) <= tol &&
                        (!measurable || order >= 1.8);
      cmp.row({fmt("%g", v), fmt("%.1f", frac), fmt("%.4g", g), fmt("%.8f", ref.e), fmt("%.8f", r.e_n), fmt("%.2e", err),
               fmt("%.2e", terr), "1e-6", fmt("%.2e", err_coarse), measurable ? fmt("%.2f", order) : "round-off",
               fmt("%.3f", r.wall_seconds)},
              pass);
    }
  }
  thr.print();
  cmp.print();
  ok = thr.all_pass() && cmp.all_pass();
  if (argc > 1) {
    cmp.write_markdown(argv[1]);
    thr.write_markdown(std::string(argv[1]) + ".capture.md");
  }
  std::printf("\n%s\n", ok ? "validation passed" : "VALIDATION FAILED");
  return ok ? 0 : 1;
}
