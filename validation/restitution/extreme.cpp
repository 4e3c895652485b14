// Validation: numerical stability on stiff and extreme two-body cases.
//
// Each case must either run correctly (no NaN, a definite outcome, and with
// gamma > 0 no gain of kinetic energy beyond what the area law's lack of a
// potential allows: see below) or stop with a diagnostic naming the cause.
// Cases, around the paper preset (two 1 x 5 rectangles, 1 m/s, gamma_N =
// 100 1/s, dt from step_advice unless stated):
//   stiffness  k_n x 1, 10, 100, 1000;
//   damping    gamma_N 0, critical (gamma_c = 2 omega0), 10 and 1000 gamma_c;
//   speed      10 and 100 x the preset's 1 m/s (face-on and vertex-on), and
//              1000 x vertex-on, deep enough to trip the overlap guard;
//   geometry   grazing corners, vertex on vertex, fast spin (100 rad/s);
//   time step  dt at the advised limit, 2 x the limit (must be refused),
//              10 x the limit forced through (must run sanely or stop).
// Energy: the area law is not conservative, so an oblique collision can end
// with more kinetic energy than it started with even with gamma > 0 (a
// rectangle spinning at 100 rad/s gains 2.7% at gamma_N = 100 1/s, the same
// at dt, dt/10 and dt/100). The check is E_T/E_T0 <= 1 for central cases;
// for the others a gain above 2% must be the model's, not the integrator's:
// the same case rerun at dt/10 must give the same ratio within 0.2%.
//
// Usage: validate_restitution_extreme [markdown-file]
#include "polydem/core/error.hpp"
#include "polydem/geometry/shapes.hpp"
#include "polydem/simulation/impact.hpp"
#include "polydem/simulation/presets.hpp"
#include "support/report.hpp"

#include <cmath>
#include <cstdio>
#include <string>

using namespace polydem;
using polydem::validation::fmt;
using polydem::validation::Report;

namespace {

struct Case {
  std::string name;
  double k_scale = 1.0, gamma = 100.0, speed = 1.0, spin = 0.0;
  double angle_a = 0.0, angle_b = 0.0, offset_x = 0.0;
  bool align_vertices = false;
  double dt_scale = 1.0;  // times the advised dt (< 0: times the limit)
  bool allow_unstable = false;
  bool central = true;
  std::string expect = "rebound";  // rebound, captured, stopped (by a guard), refused (the setup), any
};

ImpactResult run(const Case& c, StepAdvice& advice) {
  ImpactSetup s;
  AreaLaw::Params a;
  a.k_n = paper::k_n * c.k_scale;
  a.gamma_n = c.gamma;
  s.params.contact.normal = a;
  s.params.guards.interval = 100;
  s.params.allow_unstable_dt = c.allow_unstable;
  s.shape_a = paper_rectangle(5.0);
  s.shape_b = paper_rectangle(5.0);
  s.density = paper::areal_density();
  {
    SystemParams probe_params = s.params;
    System probe(probe_params);
    probe.add_shape(s.shape_a, s.density);
    advice = probe.step_advice();
  }
  s.params.dt = c.dt_scale > 0 ? c.dt_scale * advice.recommended_dt : -c.dt_scale * advice.limit_dt;
  // b above a, falling; its lowest point just above a's highest.
  const Vec2 top_a = support_point(s.shape_a, Rot::from_angle(c.angle_a), Vec2(0, 1));
  const Vec2 bottom_b = support_point(s.shape_b, Rot::from_angle(c.angle_b), Vec2(0, -1));
  const double x = c.align_vertices ? top_a.x() - bottom_b.x() : c.offset_x;
  s.pose_a = Pose(0, 0, c.angle_a);
  s.pose_b = Pose(x, top_a.y() - bottom_b.y() + 1e-4 * c.speed, c.angle_b);
  s.velocity_a = Vec2(0, 0.5 * c.speed);
  s.velocity_b = Vec2(0, -0.5 * c.speed);
  s.omega_b = c.spin;
  s.time_limit = 0.2;
  return simulate_impact(s);
}

}  // namespace

int main(int argc, char** argv) {
  const double w0 = std::sqrt(2.0 * paper::k_n / paper::areal_density()), gc = 2.0 * w0;
  std::vector<Case> cases;
  for (double k : {1.0, 10.0, 100.0, 1000.0}) {
    Case c;
    c.name = "stiffness k_n x " + fmt("%g", k);
    c.k_scale = k;
    cases.push_back(c);
  }
  for (double g : {0.0, gc, 10 * gc, 1000 * gc}) {
    Case c;
    c.name = "damping gamma_N = " + fmt("%.3g 1/s", g);
    c.gamma = g;
    // Exactly critical is the border: a rebound with e ~ 0 or a capture.
    c.expect = g > 1.5 * gc ? "captured" : (g >= gc ? "any" : "rebound");
    cases.push_back(c);
  }
  for (double v : {10.0, 100.0}) {
    Case f;
    f.name = "face-on at " + fmt("%g m/s", v);
    f.speed = v;
    cases.push_back(f);
    Case e;
    e.name = "vertex-on at " + fmt("%g m/s", v);
    e.speed = v;
    e.angle_b = M_PI / 4;
    cases.push_back(e);
  }
  {
    Case e;
    e.name = "vertex-on at 1000 m/s (too deep)";
    e.speed = 1000.0;
    e.angle_b = M_PI / 4;
    e.expect = "stopped";
    cases.push_back(e);
  }
  {
    Case g;
    g.name = "grazing corners";
    g.offset_x = 5.0 - 0.02;  // long sides overlap by 2 cm along x
    g.central = false;
    g.expect = "any";
    cases.push_back(g);
    Case vv;
    vv.name = "vertex on vertex";
    vv.angle_a = M_PI / 4;
    vv.angle_b = M_PI / 4;
    vv.align_vertices = true;
    vv.central = false;
    vv.expect = "any";
    cases.push_back(vv);
    Case sp;
    sp.name = "fast spin (100 rad/s)";
    sp.spin = 100.0;
    sp.central = false;
    sp.expect = "any";
    cases.push_back(sp);
  }
  {
    Case at;
    at.name = "dt at the stability limit";
    at.dt_scale = -1.0;
    at.expect = "any";
    cases.push_back(at);
    Case beyond;
    beyond.name = "dt = 2 x the limit (refused)";
    beyond.dt_scale = -2.0;
    beyond.expect = "refused";
    cases.push_back(beyond);
    Case forced;
    forced.name = "dt = 10 x the limit, forced";
    forced.dt_scale = -10.0;
    forced.allow_unstable = true;
    forced.expect = "any";
    cases.push_back(forced);
  }

  Report rep("stiff and extreme cases: each runs correctly or stops with a diagnostic",
             {"case", "dt [s]", "outcome", "E_T/E_T0", "max depth / size", "e_n", "diagnostic"});
  for (const Case& c : cases) {
    StepAdvice adv;
    ImpactResult r;
    bool refused = false;  // the setup refused before a step (InvalidArgument)
    try {
      r = run(c, adv);
    } catch (const InvalidArgument& e) {
      refused = true;
      r.diagnostic = e.what();
    }
    std::string r_note;
    const double dt = c.dt_scale > 0 ? c.dt_scale * adv.recommended_dt : -c.dt_scale * adv.limit_dt;
    const std::string outcome = refused ? "refused" : to_string(r.outcome);
    const bool finite = std::isfinite(r.energy_ratio) && std::isfinite(r.e_n);
    const double energy_cap = c.central ? 1.0 + 1e-9 : 1.02;
    bool ok = finite;
    if (c.expect != "any") ok = ok && outcome == c.expect;
    if (c.gamma >= gc && r.outcome == ImpactOutcome::rebound) ok = ok && std::abs(r.e_n) <= 1e-3;
    if (r.outcome == ImpactOutcome::stopped) ok = ok && !r.diagnostic.empty();
    else if (c.gamma > 0 && r.energy_ratio > energy_cap) {
      if (c.central) {
        ok = false;
      } else {
        Case fine = c;
        fine.dt_scale = c.dt_scale / 10.0;
        StepAdvice unused;
        const ImpactResult rf = run(fine, unused);
        const bool model = std::abs(rf.energy_ratio - r.energy_ratio) <= 2e-3;
        ok = ok && model;
        r_note = model ? fmt("gain is the model's: %.5f at dt/10", rf.energy_ratio)
                       : fmt("gain changes with dt: %.5f at dt/10", rf.energy_ratio);
      }
    }
    std::string diag = r.diagnostic.empty() ? r_note : r.diagnostic.substr(0, 90);
    if (r.diagnostic.size() > 90) diag += "...";
    rep.row({c.name, fmt("%.3g", dt), outcome, fmt("%.5f", r.energy_ratio),
             fmt("%.3g", r.max_depth / 1.0 / std::sqrt(5.0)), fmt("%.4f", r.e_n), diag.empty() ? "-" : diag},
            ok);
  }
  rep.print();
  if (argc > 1) rep.write_markdown(argv[1]);
  std::printf("\n%s\n", rep.all_pass() ? "validation passed" : "VALIDATION FAILED");
  return rep.all_pass() ? 0 : 1;
}
