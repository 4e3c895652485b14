#include "polydem/simulation/impact.hpp"

#include "polydem/core/error.hpp"
#include "polydem/geometry/overlap_polygon_polygon.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace polydem {

namespace {

// Signed gap between the bodies [m]: minus the depth when they overlap, the
// separating-axis gap (polygons) or centre distance minus radii (discs) when
// apart; NaN where no cheap gap exists (polygon against disc).
double signed_gap(const Shape& a, const Pose& pa, const Shape& b, const Pose& pb, const GeometryTolerances& tol) {
  const ContactGeometry g = collide(a, pa, b, pb, tol, false);
  if (g.touching) return -g.depth;
  if (a.kind() == ShapeKind::polygon && b.kind() == ShapeKind::polygon)
    return separating_axis_gap(a.polygon(), pa, b.polygon(), pb);
  if (a.kind() == ShapeKind::disc && b.kind() == ShapeKind::disc)
    return (pb.position - pa.position).norm() - a.disc().radius() - b.disc().radius();
  return std::nan("");
}

// Time within a step at which a gap going from g0 to g1 crosses zero, as a
// fraction of the step (linear interpolation; 1 where it cannot be judged).
double crossing_fraction(double g0, double g1) {
  if (!std::isfinite(g0) || !std::isfinite(g1) || g0 == g1) return 1.0;
  return std::clamp(g0 / (g0 - g1), 0.0, 1.0);
}

// The steps that land the pair on its next contact end (onset or end),
// found by trial steps from a saved copy of the state: after two equal steps
// of H/2 the force pass sees the contact changed (begun, or ended) for H
// beyond the end and not before it; H is bracketed within two steps and
// bisected to round-off. Returns the steps to take (empty: no end within two
// steps; the caller tries again a step later). The two equal steps stop just
// short of the end, so the forces of their last evaluation are still those
// before it (its left limit). Except with Gear (a tiny step would spoil its
// rescaled history), a tiny third step then crosses the end, so that the
// forces carried into the next step are those after it (its right limit).
// With both limits in their places velocity Verlet keeps its second order
// through the jump of the damping force. The system is left as it was found.
std::vector<double> plan_landing(System& sys, bool touched, double estimate, double dt, bool gear) {
  std::ostringstream saved_out;
  sys.save_state(saved_out);
  const std::string saved = saved_out.str();
  auto restore = [&] {
    std::istringstream in(saved);
    sys.load_state(in);
    sys.set_dt(dt);
  };
  // Whether the force pass's view of the contact has changed after `steps`.
  auto crossed = [&](const std::vector<double>& steps) {
    restore();
    for (double h : steps) {
      sys.set_dt(h);
      sys.step();
    }
    sys.set_dt(dt);
    return (sys.contact_stats().contacts > 0) != touched;
  };
  double lo = 0.0, hi = std::clamp(estimate, 0.05 * dt, 2.0 * dt);
  while (!crossed({0.5 * hi, 0.5 * hi})) {
    if (hi >= 2.0 * dt) {
      restore();
      return {};
    }
    lo = hi;
    hi = std::min(1.25 * hi, 2.0 * dt);
  }
  // To 1e-10 dt: the tiny step then changes the result by about 1e-10 of a
  // step's damping impulse, far below the scheme's own error.
  for (int it = 0; it < 200 && hi - lo > 1e-10 * dt; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (crossed({0.5 * mid, 0.5 * mid}) ? hi : lo) = mid;
  }
  if (lo < 0.05 * dt && gear) {  // too short for Gear's history: step over this end
    restore();
    return {};
  }
  std::vector<double> plan;
  if (lo > 0.0) plan = {0.5 * lo, 0.5 * lo};
  if (!gear) {
    // The tiny step across, grown until it crosses.
    double tiny = std::max(hi - lo, 1e-12 * dt);
    std::vector<double> trial;
    for (int it = 0; it < 60; ++it, tiny *= 4.0) {
      trial = plan;
      trial.push_back(tiny);
      if (crossed(trial)) break;
    }
    plan = trial;
  }
  restore();
  return plan;
}

}  // namespace

const char* to_string(ImpactOutcome o) {
  switch (o) {
    case ImpactOutcome::rebound: return "rebound";
    case ImpactOutcome::captured: return "captured";
    case ImpactOutcome::missed: return "missed";
    case ImpactOutcome::stopped: return "stopped";
  }
  return "?";
}

namespace {
ImpactResult run_impact(const ImpactSetup& s, System& sys);
}  // namespace

ImpactResult simulate_impact(const ImpactSetup& s) {
  // The setup's faults are the caller's: refused here (InvalidArgument),
  // before a step. Only a guard that stops a valid run gives 'stopped'.
  // (System and add_particle() refuse a bad dt, law, pose or velocity.)
  require(std::isfinite(s.time_limit) && s.time_limit > 0.0, "simulate_impact", "time_limit must be finite and > 0 s");
  SystemParams sp = s.params;
  sp.box = Box::open();
  System sys(sp);
  const auto a = sys.add_shape(s.shape_a, s.density);
  const auto b = sys.add_shape(s.shape_b, s.density);
  sys.add_particle(a, s.pose_a, s.velocity_a, s.omega_a);
  sys.add_particle(b, s.pose_b, s.velocity_b, s.omega_b);
  if (collide(s.shape_a, s.pose_a, s.shape_b, s.pose_b).touching)
    throw InvalidArgument("simulate_impact: the bodies overlap at the start; start them apart");
  if (const double limit = sys.step_advice().limit_dt; !sp.allow_unstable_dt && sp.dt > limit)
    throw InvalidArgument("simulate_impact: dt = " + format_number(sp.dt) + " s exceeds the stability limit " +
                          format_number(limit) +
                          " s of these bodies and laws; allowed: 0 < dt <= that (or params.allow_unstable_dt)");
  try {
    return run_impact(s, sys);
  } catch (const SimulationError& e) {
    ImpactResult r;
    r.outcome = ImpactOutcome::stopped;
    r.diagnostic = e.what();
    return r;
  } catch (const InvalidArgument& e) {
    // Mid-run: a step the contact-end planner chose (up to 2 dt) that the
    // System refused as unstable; the run stops there.
    const std::string what = e.what();
    ImpactResult r;
    r.outcome = ImpactOutcome::stopped;
    r.diagnostic = what;
    return r;
  }
}

namespace {
ImpactResult run_impact(const ImpactSetup& s, System& sys) {
  const SystemParams sp = sys.params();  // a copy: the landing steps change the dt

  ImpactResult r;
  const Particles& p = sys.particles();
  auto energy = [&] { return sys.translational_energy() + sys.rotational_energy(); };
  // Kinetic energy in the centre-of-mass frame: less M |V|^2 / 2.
  auto energy_cm = [&] {
    const double m0 = p.mass[0], m1 = p.mass[1];
    const Vec2 momentum = m0 * Vec2(p.vx[0], p.vy[0]) + m1 * Vec2(p.vx[1], p.vy[1]);
    return energy() - 0.5 * momentum.squaredNorm() / (m0 + m1);
  };
  const double e0 = energy(), e0_cm = energy_cm();
  Vec2 vn_before = Vec2::Zero(), arm_a = Vec2::Zero(), arm_b = Vec2::Zero();
  Vec2 t = Vec2(0, 1);
  double un_before = 0.0, ut_before = 0.0;
  bool touched = false, have_geometry = false;
  double wa_before = 0.0, wb_before = 0.0, angle_a0 = 0.0, angle_b0 = 0.0, speed_before = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto limit = static_cast<std::uint64_t>(std::ceil(s.time_limit / sp.dt));
  // The state just before the step that makes first contact.
  Vec2 va_prev(p.vx[0], p.vy[0]), vb_prev(p.vx[1], p.vy[1]);
  double wa_prev = p.omega[0], wb_prev = p.omega[1];
  auto gap_now = [&] {
    return signed_gap(s.shape_a, Pose(Vec2(p.x[0], p.y[0]), p.angle[0]), s.shape_b,
                      Pose(Vec2(p.x[1], p.y[1]), p.angle[1]), sp.tolerances);
  };
  double gap_prev = gap_now(), t_on = 0.0, t_off = 0.0;
  const double dt = sp.dt;
  // Steps planned to land on a contact end, taken front to back.
  std::vector<double> plan;
  std::size_t planned = 0;
  bool landed_onset = false, landed_end = false;
  const bool gear = sp.integrator == IntegratorKind::gear_pc5;
  for (std::uint64_t k = 0; k < limit; ++k) {
    // Land on the next contact end once it is less than about two steps away.
    if (s.locate_ends && planned == plan.size() && std::isfinite(gap_prev) && !(touched ? landed_end : landed_onset)) {
      const Vec2 dv(p.vx[1] - p.vx[0], p.vy[1] - p.vy[0]);
      const Vec2 d(p.x[1] - p.x[0], p.y[1] - p.y[0]);
      const double closing = d.norm() > 0.0 ? -dv.dot(d) / d.norm() : 0.0;  // > 0 while approaching
      const double rate = touched ? -closing : closing;                      // speed toward the end
      const double dist = touched ? -gap_prev : gap_prev;                    // gap, or depth
      if (rate > 0.0 && dist > 0.0 && dist < 2.0 * rate * dt) {
        plan = plan_landing(sys, touched, dist / rate, dt, gear);
        planned = 0;
        if (!plan.empty()) (touched ? landed_end : landed_onset) = true;
      }
    }
    const double step = planned < plan.size() ? plan[planned++] : dt;
    if (step != dt) sys.set_dt(step);
    sys.step();
    if (step != dt) sys.set_dt(dt);
    const bool now = sys.contact_stats().contacts > 0;
    const double gap = gap_now();
    if (now && !touched) t_on = sys.time() - step * (1.0 - crossing_fraction(gap_prev, gap));
    if (!now && touched) t_off = sys.time() - step * (1.0 - crossing_fraction(gap_prev, gap));
    gap_prev = gap;
    if (now && !touched) {
      touched = true;
      vn_before = vb_prev - va_prev;
      wa_before = wa_prev;
      wb_before = wb_prev;
    }
    if (touched && !have_geometry) {
      // The forces saw an overlap at the predicted state; the corrected one
      // may be a hair apart. The geometry is taken at the first corrected
      // state that overlaps (a step or two later at most).
      const Pose pa(Vec2(p.x[0], p.y[0]), p.angle[0]), pb(Vec2(p.x[1], p.y[1]), p.angle[1]);
      const ContactGeometry g = collide(s.shape_a, pa, s.shape_b, pb, sp.tolerances);
      if (g.touching) {
        have_geometry = true;
        r.normal = g.normal;
        t = g.tangent;
        arm_a = g.arm_i;
        arm_b = g.arm_j;
        angle_a0 = p.angle[0];
        angle_b0 = p.angle[1];
        const Vec2 u = vn_before + wb_before * perp_ccw(arm_b) - wa_before * perp_ccw(arm_a);
        un_before = u.dot(r.normal);
        ut_before = u.dot(t);
        speed_before = u.norm();
      }
    }
    if (s.record_energy && touched) {
      r.trace_time.push_back(sys.time() - t_on);
      r.trace_energy.push_back(energy() / e0);
    }
    if (now) {
      ++r.steps_in_contact;
      if (gap < 0.0) r.max_depth = std::max(r.max_depth, -gap);  // the gap is minus the depth while touching
    }
    if (touched && !now) break;
    va_prev = Vec2(p.vx[0], p.vy[0]);
    vb_prev = Vec2(p.vx[1], p.vy[1]);
    wa_prev = p.omega[0];
    wb_prev = p.omega[1];
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sys.check_energy();  // a blow-up shorter than the guard's interval is caught here
  if (!touched) return r;
  r.outcome = sys.contact_stats().contacts > 0 ? ImpactOutcome::captured : ImpactOutcome::rebound;
  r.duration = (r.outcome == ImpactOutcome::rebound ? t_off : sys.time()) - t_on;
  // The same material points after the collision: the arms turned with the bodies.
  const Vec2 v = Vec2(p.vx[1] - p.vx[0], p.vy[1] - p.vy[0]);
  const Vec2 arm_a1 = Rot::from_angle(p.angle[0] - angle_a0).apply(arm_a);
  const Vec2 arm_b1 = Rot::from_angle(p.angle[1] - angle_b0).apply(arm_b);
  const Vec2 u = v + p.omega[1] * perp_ccw(arm_b1) - p.omega[0] * perp_ccw(arm_a1);
  r.e_n = un_before != 0.0 ? -u.dot(r.normal) / un_before : 0.0;
  // Undefined for an impact with (almost) no tangential motion: below 1e-3 of the speed.
  r.e_t = std::abs(ut_before) > 1e-3 * speed_before ? -u.dot(t) / ut_before : std::nan("");
  r.energy_ratio = energy() / e0;
  r.energy_ratio_cm = e0_cm > 0.0 ? energy_cm() / e0_cm : 1.0;
  return r;
}

}  // namespace

}  // namespace polydem
