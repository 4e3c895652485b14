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
#include "support/work_precision.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace polydem;
using polydem::validation::fmt;
using polydem::validation::Cheapest;
using polydem::validation::OrderFit;
using polydem::validation::Report;
using polydem::validation::WorkPrecisionPlot;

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

// The undamped contact time and the damping gamma* above which the contact
// never ends (bisection on a log scale to a relative 1e-6).
struct Capture {
  double tc0, horizon, gstar, below;  // below: the bracket's lower end (rebounds)
};
Capture capture_threshold(const Oscillator& elastic, double v) {
  const double tc0 = reference(elastic, v, 1e9).duration, horizon = 50.0 * tc0;
  double hi = 1.0 / tc0;
  while (!reference({elastic.k_over_m, hi}, v, horizon).captured) hi *= 2.0;
  double lo = 0.5 * hi;
  for (int it = 0; it < 20; ++it) {
    const double mid = std::sqrt(lo * hi);
    (reference({elastic.k_over_m, mid}, v, horizon).captured ? hi : lo) = mid;
  }
  return {tc0, horizon, std::sqrt(lo * hi), lo};
}

ImpactResult simulate(double gamma, double v, double dt, double limit,
                      IntegratorKind integ = IntegratorKind::velocity_verlet) {
  ImpactSetup s;
  AreaLaw::Params a;
  a.gamma_n = gamma;
  s.params.contact.normal = a;
  s.params.integrator = integ;
  s.params.dt = dt;
  s.params.guards.interval = 0;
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
    const Capture c = capture_threshold(elastic, v);
    const double tc0 = c.tc0, horizon = c.horizon, gstar = c.gstar, lo = c.below;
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

  // Work-precision at 1 m/s, undamped and at 0.3 gamma*: each integrator
  // from 100 to 3e4 steps per undamped contact time.
  Report wp("vertex-into-face work-precision (1 m/s): error of e against wall time per collision",
            {"gamma / gamma*", "integrator", "steps/contact", "e rel. error", "wall [ms]", "observed order", "required"});
  WorkPrecisionPlot plot(argc > 1 ? std::string(argv[1]) + ".work_precision" : "");
  std::vector<std::string> cheapest;
  {
    const double v = 1.0;
    const Oscillator elastic{paper::k_n / meff, 0.0};
    const Capture c = capture_threshold(elastic, v);
    const double tc0 = c.tc0, horizon = c.horizon, gstar = c.gstar;
    for (double frac : {0.0, 0.3}) {
      const Reference ref = reference({elastic.k_over_m, frac * gstar}, v, horizon);
      Cheapest best3{1e-3}, best6{1e-6};
      for (auto integ : {IntegratorKind::gear_pc5, IntegratorKind::velocity_verlet, IntegratorKind::semi_implicit_euler}) {
        const double need = integ == IntegratorKind::velocity_verlet ? 1.8 : 0.8;
        OrderFit fit;
        for (double n : {100.0, 300.0, 1e3, 3e3, 1e4, 3e4}) {
          const ImpactResult r = simulate(frac * gstar, v, tc0 / n, horizon, integ);
          const double err = r.outcome == ImpactOutcome::rebound ? std::max(std::abs(r.e_n / ref.e - 1), 1e-16) : 1.0;
          fit.add(n, err);
          const bool last = n == 3e4;
          wp.row({fmt("%.1f", frac), to_string(integ), fmt("%.0f", n), fmt("%.2e", err), fmt("%.3f", 1e3 * r.wall_seconds),
                  fit.shown(last), last ? fmt(">= %.1f", need) : "-"},
                 r.outcome == ImpactOutcome::rebound && (!(last && fit.judged()) || fit.order() >= need));
          plot.add(fmt("%.1f", frac), to_string(integ), n, err, 1e3 * r.wall_seconds);
          const std::string who = std::string(to_string(integ)) + fmt(" at %.0f steps", n);
          best3.offer(err, r.wall_seconds, who);
          best6.offer(err, r.wall_seconds, who);
        }
      }
      cheapest.push_back(fmt("gamma = %.1f gamma*: cheapest at 1e-3: ", frac) + best3.said() + "; at 1e-6: " + best6.said());
    }
  }
  if (plot.draw("work-precision: vertex-into-face restitution (GSL reference), error of e against wall time per collision",
                {"0.0", "0.3"}, {"gamma = 0", "gamma = 0.3 gamma*"}, {"gear_pc5", "velocity_verlet", "semi_implicit_euler"}))
    wp.figure(plot.png_name(), "work-precision diagram of the vertex impact: error of e against wall time per collision");
  thr.print();
  cmp.print();
  wp.print();
  for (const auto& c : cheapest) {
    std::printf("%s\n", c.c_str());
    wp.note(c);
  }
  ok = thr.all_pass() && cmp.all_pass() && wp.all_pass();
  if (argc > 1) {
    cmp.write_markdown(argv[1]);
    thr.write_markdown(std::string(argv[1]) + ".capture.md");
    wp.write_markdown(std::string(argv[1]) + ".work_precision.md");
  }
  std::printf("\n%s\n", ok ? "validation passed" : "VALIDATION FAILED");
  return ok ? 0 : 1;
}
