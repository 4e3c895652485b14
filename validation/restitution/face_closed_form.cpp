// Validation: face-to-face central impact of two rectangles against the closed
// form of a damped linear oscillator.
//
// Two 1 x 5 rectangles of the paper preset meet on their long faces at
// 1 m/s. The overlap area is 5 m x depth, so m_eff x'' = -k_n 5 x - m_eff
// gamma x' during contact: with omega0^2 = 5 k_n / m_eff, below critical
// damping (gamma_c = 2 omega0)
//   t_c = pi / sqrt(omega0^2 - gamma^2/4),   e = exp(-gamma t_c / 2),
// and above it the pair never separates (x decays to 0 without crossing):
// the outcome must be "captured".
//
// The damping force of the paper's law jumps at first contact (to
// m_eff gamma v) and again at the end (from about -m_eff gamma v' to 0: the
// unclamped law is attractive there). A fixed step that crosses a jump makes
// the restitution first order in dt, with an error that depends on where in
// the step the jump falls; a step that divides t_c exactly puts both ends at
// the same phase, where their errors cancel and any integrator looks far
// better than it is. So every error below is the worst over four detuned
// steps (generic phases), and the impact driver lands its steps on the
// contact's ends (ImpactSetup::locate_ends). With that, velocity Verlet is
// second order; Gear PC5 stays first order: its single corrector evaluation
// turns a jump in acceleration into an O(dt) velocity error in the step
// after it (a measured property of the scheme, reported here).
//
// Tables: (1) e and t_c for gamma from 0 to 0.95 gamma_c: velocity Verlet at
// 1e5 steps per collision, required to max(1e-6 e, 1e-9) up to 0.9 gamma_c
// (reported beyond: see the code); Gear PC5 at 1e4
// steps and both at the paper's dt = 1e-6 s beside it, reported; above
// critical damping the outcome must be "captured"; (2) the preset's
// calibration: energy ratio 0.3 at gamma = 1e3 1/s; (3) work-precision: error
// of e against wall time for each integrator over two and a half decades of
// dt, undamped and at gamma = 0.3 gamma_c, with the observed order (least
// squares over the points above round-off, 1e-10), required >= 1.8 for
// Verlet, >= 0.8 for Gear and semi-implicit Euler where three or more points
// lie above round-off (the undamped Verlet reaches it at 1000 steps).
//
// Usage: validate_restitution_face [markdown-file]
#include "polydem/geometry/shapes.hpp"
#include "polydem/simulation/impact.hpp"
#include "polydem/simulation/presets.hpp"
#include "support/report.hpp"
#include "support/work_precision.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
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

const double kD = 5.0;

double omega0() { return std::sqrt(2.0 * paper::k_n / paper::areal_density()); }

ImpactResult face_on(double gamma, double dt, IntegratorKind integ, double speed = 1.0) {
  // (speed 1 m/s relative; the bodies start 1e-4 m apart)
  ImpactSetup s;
  AreaLaw::Params a;
  a.k_n = paper::k_n;
  a.gamma_n = gamma;
  s.params.contact.normal = a;
  s.params.integrator = integ;
  s.params.dt = dt;
  s.params.guards.interval = 0;
  s.params.allow_unstable_dt = true;  // the sweep goes to coarse steps on purpose
  s.shape_a = paper_rectangle(kD);
  s.shape_b = paper_rectangle(kD);
  s.density = paper::areal_density();
  s.pose_a = Pose(0, 0, 0);
  s.pose_b = Pose(0, 1.0 + 1e-4, 0);
  s.velocity_a = Vec2(0, 0.5 * speed);
  s.velocity_b = Vec2(0, -0.5 * speed);
  const double w0 = omega0();
  s.time_limit = 20.0 * M_PI / w0 + 2e-4 / speed;
  return simulate_impact(s);
}

// The worst result over four detuned steps around dt: generic phases of the
// contact's ends within a step.
struct Worst {
  ImpactResult r;
  double e_err = 0.0, t_err = 0.0, wall = 0.0;
};
Worst worst_over_phases(double gamma, double dt, IntegratorKind integ, double e, double tc) {
  Worst w;
  for (double detune : {1.0, 1.0137, 1.0291, 1.0473}) {
    const ImpactResult r = face_on(gamma, dt * detune, integ);
    const double ee = std::abs(r.e_n - e), te = std::abs(r.duration / tc - 1);
    if (ee >= w.e_err) {
      w.e_err = ee;
      w.r = r;
    }
    w.t_err = std::max(w.t_err, te);
    w.wall += 0.25 * r.wall_seconds;
  }
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  const double w0 = omega0(), gc = 2.0 * w0;
  bool ok = true;

  Report closed("face-to-face impact (1 x 5 rectangles, paper preset, 1 m/s): closed form of the damped oscillator",
                {"gamma / gamma_c", "gamma [1/s]", "e exact", "Verlet 1e5: |de|/e", "t_c rel. error", "Gear 1e4: |de|/e",
                 "dt = 1e-6 s: Verlet, Gear", "tolerance", "wall [s]"});
  for (double frac : {0.0, 0.05, 0.1, 0.3, 0.5, 0.7, 0.9, 0.95}) {
    const double g = frac * gc;
    const double tc = M_PI / std::sqrt(w0 * w0 - 0.25 * g * g);
    const double e = std::exp(-0.5 * g * tc);
    const Worst v = worst_over_phases(g, tc / 1e5, IntegratorKind::velocity_verlet, e, tc);
    const Worst gr = worst_over_phases(g, tc / 1e4, IntegratorKind::gear_pc5, e, tc);
    const Worst vp = worst_over_phases(g, paper::dt, IntegratorKind::velocity_verlet, e, tc);
    const Worst gp = worst_over_phases(g, paper::dt, IntegratorKind::gear_pc5, e, tc);
    const double tol = std::max(1e-6 * e, 1e-9);
    // Required up to 0.9 gamma_c; at 0.95 (e ~ 7e-5) the end of contact is
    // located only approximately (depth / separation speed while the bodies
    // still decelerate hard), so that row is reported.
    const bool required = frac <= 0.9;
    const bool pass = !required || (v.r.outcome == ImpactOutcome::rebound && v.e_err <= tol && v.t_err <= 1e-6);
    closed.row({fmt("%.2f", frac), fmt("%.1f", g), fmt("%.6g", e), fmt("%.2e", v.e_err / e), fmt("%.2e", v.t_err),
                fmt("%.2e", gr.e_err / e), fmt("%.1e", vp.e_err / e) + fmt(", %.1e", gp.e_err / e),
                required ? "max(1e-6 e, 1e-9)" : "reported", fmt("%.3f", 4 * (v.wall + gr.wall + vp.wall + gp.wall))},
               pass);
  }
  for (double frac : {1.5, 10.0}) {
    const ImpactResult r = face_on(frac * gc, 2e-7, IntegratorKind::gear_pc5);
    closed.row({fmt("%.1f", frac), fmt("%.0f", frac * gc), "no rebound", std::string("outcome: ") + to_string(r.outcome),
                fmt("max depth %.3g m", r.max_depth), "-", "-", "captured", fmt("%.3f", r.wall_seconds)},
               r.outcome == ImpactOutcome::captured);
  }
  closed.print();
  ok = ok && closed.all_pass();

  Report cal("paper preset calibration (velocity Verlet): rho = 2 k_n / omega0^2 so that E_T/E_T0 = 0.3 at gamma_N = 1e3 1/s, 1 m/s face-on",
             {"dt", "energy ratio", "rel. error", "t_c [s]", "steps/collision", "tolerance"});
  for (double dt : {paper::dt, paper::undamped_collision_time() / 1e4}) {
    const ImpactResult r = face_on(paper::calibration_gamma, dt, IntegratorKind::velocity_verlet);
    const double err = r.energy_ratio / paper::calibration_energy_ratio - 1;
    const bool required = dt < paper::dt;
    cal.row({fmt("%.3g s", dt), fmt("%.8f", r.energy_ratio), fmt("%.2e", err), fmt("%.6e", r.duration),
             fmt("%.0f", r.duration / dt), required ? "1e-6" : "reported"},
            !required || std::abs(err) <= 1e-6);
  }
  cal.print();
  std::printf("preset: rho = %.6e kg/m^2, undamped t_c = %.6e s (%.0f steps at dt = 1e-6 s)\n", paper::areal_density(),
              paper::undamped_collision_time(), paper::undamped_collision_time() / paper::dt);
  ok = ok && cal.all_pass();

  Report wp("work-precision: error of e against wall time per collision (generic phases)",
            {"gamma / gamma_c", "integrator", "steps/collision", "e rel. error", "wall [ms]", "observed order", "required"});
  // The work-precision diagram: one curve per damping and integrator.
  WorkPrecisionPlot plot(argc > 1 ? std::string(argv[1]) + ".work_precision" : "");
  for (double frac : {0.0, 0.3}) {
    const double g = frac * gc;
    const double tc = M_PI / std::sqrt(w0 * w0 - 0.25 * g * g);
    const double e = std::exp(-0.5 * g * tc);
    Cheapest best3{1e-3}, best6{1e-6};
    for (auto integ : {IntegratorKind::gear_pc5, IntegratorKind::velocity_verlet, IntegratorKind::semi_implicit_euler}) {
      const double need = integ == IntegratorKind::velocity_verlet ? 1.8 : 0.8;
      OrderFit fit;  // the undamped Verlet reaches round-off at 1000 steps
      for (double n : {100.0, 300.0, 1e3, 3e3, 1e4, 3e4}) {
        const Worst w = worst_over_phases(g, tc / n, integ, e, tc);
        const double err = std::max(w.e_err / e, 1e-16);
        fit.add(n, err);
        const bool last = n == 3e4;
        wp.row({fmt("%.1f", frac), to_string(integ), fmt("%.0f", n), fmt("%.2e", err), fmt("%.3f", 1e3 * w.wall),
                fit.shown(last), last ? fmt(">= %.1f", need) : "-"},
               !(last && fit.judged()) || fit.order() >= need);
        plot.add(fmt("%.1f", frac), to_string(integ), n, err, 1e3 * w.wall);
        const std::string who = std::string(to_string(integ)) + fmt(" at %.0f steps", n);
        best3.offer(err, w.wall, who);
        best6.offer(err, w.wall, who);
      }
    }
    std::printf("gamma = %.1f gamma_c: cheapest at 1e-3: %s; at 1e-6: %s\n", frac, best3.said().c_str(),
                best6.said().c_str());
  }
  if (plot.draw("work-precision: face-to-face restitution (closed form), error of e against wall time per collision",
                {"0.0", "0.3"}, {"gamma = 0", "gamma = 0.3 gamma_c"},
                {"gear_pc5", "velocity_verlet", "semi_implicit_euler"}))
    wp.figure(plot.png_name(), "work-precision diagram: error of e against wall time per collision");
  wp.print();
  ok = ok && wp.all_pass();
  if (argc > 1) {
    closed.write_markdown(argv[1]);
    cal.write_markdown(std::string(argv[1]) + ".calibration.md");
    wp.write_markdown(std::string(argv[1]) + ".work_precision.md");
  }
  std::printf("\n%s\n", ok ? "validation passed" : "VALIDATION FAILED");
  return ok ? 0 : 1;
}
