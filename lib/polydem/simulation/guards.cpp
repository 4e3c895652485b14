// Stage 7 of a step, the guards: a non-finite state, an overlap too deep
// for the contact geometry, and energy growth stop the run with a message
// that names the particles, the time and the likely cause.
#include "polydem/simulation/system.hpp"

#include "polydem/core/error.hpp"
#include "polydem/simulation/activity_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace polydem {

void System::check_finite() const {
  // NaN and infinities propagate through a sum: one vectorisable pass, and
  // the particle-by-particle search only when it fails.
  double sum = 0.0;
  if (act_) {  // sleepers keep the finite values they fell asleep with
    // Each thread summed its own run of the awake list after its
    // correction (activity_stages(), stage 6a): the serial sum would pull
    // every awake particle's state to this thread at every step, and the
    // next predict would have to fetch it back.
    bool finite = true;
    for (const TeamSlot& t : team_) finite = finite && t.finite;
    if (finite) return;
    for (const std::uint32_t i : act_->active)
      sum += finiteness_term(s_.p, i);
  } else {
    for (std::size_t i = 0; i < s_.p.size(); ++i)
      sum += finiteness_term(s_.p, i);
  }
  if (std::isfinite(sum)) return;
  const std::size_t i = first_non_finite(0, s_.p.size());
  if (i < s_.p.size()) throw_non_finite(i);
}

// The first slot in [begin, end) whose position or velocity is not finite
// (end if none).
std::size_t System::first_non_finite(std::size_t begin, std::size_t end) const {
  for (std::size_t i = begin; i < end; ++i)
    if (!(std::isfinite(s_.p.x[i]) && std::isfinite(s_.p.y[i]) && std::isfinite(s_.p.vx[i]) &&
          std::isfinite(s_.p.vy[i]) && std::isfinite(s_.p.angle[i]) && std::isfinite(s_.p.omega[i])))
      return i;
  return end;
}

void System::throw_non_finite(std::size_t i) const {
  std::ostringstream m;
  m << "particle id " << s_.p.id[i] << " has a non-finite position or velocity at t = " << s_.time << " s (step " << s_.steps
    << "); its contacts:";
  for (const CandidatePair& c : s_.pairs.pairs())
    if (c.in_contact && (c.i == i || c.j == i)) m << ' ' << s_.p.id[c.i == i ? c.j : c.i];
  const StepAdvice a = step_advice();
  m << ". Likely cause: dt = " << s_.params.dt << " s is too large for the stiffest contact (limit " << a.limit_dt
    << " s)" << damping_advice(", or ") << " or an overlap grew deep enough to turn the force law unstable";
  throw SimulationError(m.str());
}

// Strong damping: each scheme is stable on a damped mode v' = -lambda v
// only while lambda dt stays below its limit (step_rule(): Gear PC5 0.164,
// velocity Verlet 1, semi-implicit Euler 2; tested on that mode). The
// damping force m_eff gamma_N v_n acts at the contact point, so one contact
// off the particles' centres damps at up to (1 + m r^2 / I) gamma_N (r the
// bounding radius: 4 for any rectangle, 3.9 at the ends of the paper's
// rods; tested on such a pair), and a particle pressed by several
// neighbours in a cluster faster still: in the paper's gas at gamma_N =
// 3000 1/s, Gear at dt = 2.4e-5 s (gamma_N dt = 0.07) blew up once clusters
// formed in 6 runs of 6, at 1.2e-5 s (0.036) in 3 of 4, and 6e-6 s (0.018)
// ran. Hence the hint once gamma_N dt exceeds about a ninth of the scheme's
// limit (StepRule::damped_hint, Gear: 0.018; empty below; the paper's strong
// damping runs Gear at 0.024, where it is one of the possible causes, not
// the likely one). The clause follows `lead`, which joins it to the
// message before it.
std::string System::damping_advice(const std::string& lead) const {
  const double gamma = s_.params.contact.damping_rate();
  const StepRule rule = step_rule(s_.params.integrator);
  const double hint = rule.damped_hint;
  if (!(gamma * s_.params.dt > hint)) return "";
  double lever = 1.0;  // the largest 1 + m r^2 / I of the shapes (discs: normals through the centre)
  for (std::size_t k = 0; k < s_.shapes.size(); ++k)
    if (s_.shapes[k].kind() == ShapeKind::polygon && s_.shape_inertia[k] > 0.0) {
      const double r = s_.shapes[k].bounding_radius();
      lever = std::max(lever, 1.0 + s_.shape_mass[k] * r * r / s_.shape_inertia[k]);
    }
  char arms[96] = "";
  if (lever > 1.01)
    std::snprintf(arms, sizeof arms, "; one contact off the centres up to %.2g times (lever arms)", lever);
  char m[480];
  std::snprintf(m, sizeof m,
                "too large for damping this strong (gamma_N dt = %.3g; in a cluster the fastest modes are several "
                "times gamma_N%s, and %s needs their rate x dt below about %.2g: try dt <= %.3g / gamma_N = %.3g s%s)",
                gamma * s_.params.dt, arms, to_string(s_.params.integrator), rule.damped_limit, hint, hint / gamma,
                s_.params.integrator == IntegratorKind::gear_pc5 ? ", or velocity Verlet, stable to 1" : "");
  return lead + m;
}

void System::check_energy() {
  // Spread over processes: the sums are every process's (the same on all),
  // so every process takes the same decision.
  const double e = translational_energy() + rotational_energy();
  const double bound = e + owned_sum(s_.stats.elastic_bound);
  // Without external forces, kinetic energy can only come from elastic
  // energy already stored, which elastic force x depth bounds from above.
  const double tolerance = s_.params.contact.has_potential() ? s_.params.guards.energy_tolerance : s_.params.guards.energy_tolerance_area;
  if (s_.guard_energy >= 0.0 && e > (1.0 + tolerance) * s_.guard_energy + 1e-300) {
    std::ostringstream m;
    m << "kinetic energy grew to " << e << " J at t = " << s_.time << " s, more than " << 100.0 * tolerance
      << "% above the bound " << s_.guard_energy << " J (energy plus stored elastic energy) at t = " << s_.guard_time
      << " s. Likely cause: dt = " << s_.params.dt << " s too large ";
    const double advised = step_advice().recommended_dt;
    if (s_.params.dt > advised * (1.0 + 1e-12)) m << "(advised " << advised << " s)";
    else m << "for this state, though it is the step advised for one contact (" << advised << " s): set a smaller dt";
    m << damping_advice(", or ") << ", or overlaps so deep that the contact geometry jumps";
    throw SimulationError(m.str());
  }
  s_.guard_energy = bound;
  s_.guard_time = s_.time;
}

// 7. guards. Spread over processes, every process checks its own slots and
// contacts; a guard that trips on one stops all with its message (the
// first process's, in process order), and the energy check runs on the
// processes' sums.
void System::after_step() {
  if (halo_) {
    std::string stop;
    try {
      local_guards();
    } catch (const SimulationError& e) {
      stop = e.what();
    }
    stop = agreed(stop);
    if (!stop.empty()) throw SimulationError(stop);
  } else {
    local_guards();
  }
  if (s_.params.guards.interval > 0 && s_.steps % static_cast<std::uint64_t>(s_.params.guards.interval) == 0) check_energy();
}

// The non-finite state and the overlap depth.
void System::local_guards() {
  check_finite();
  if (s_.params.guards.max_overlap_fraction > 0.0 && s_.stats.max_depth_ratio > s_.params.guards.max_overlap_fraction) {
    std::ostringstream m;
    if (s_.stats.deepest_j == ContactStats::kWall)
      m << "the overlap of particle (id) " << s_.p.id[s_.stats.deepest_i] << " and a wall reached "
        << 100.0 * s_.stats.max_depth_ratio << "% of the particle's size";
    else
      m << "the overlap of particles (ids) " << s_.p.id[s_.stats.deepest_i] << " and " << s_.p.id[s_.stats.deepest_j]
        << " reached " << 100.0 * s_.stats.max_depth_ratio << "% of the smaller one's size";
    m << " at t = " << s_.time << " s (limit " << 100.0 * s_.params.guards.max_overlap_fraction
      << "%). Likely cause: an impact too fast for k_n (or k_n too soft for the speeds); raise k_n or "
         "SystemParams::guards.max_overlap_fraction";
    // Under strong damping an unstable step also drives overlaps deep (Gear
    // PC5 past t_c/25 in the paper's gas): name it, as the other guards do.
    m << damping_advice("; or dt = " + format_number(s_.params.dt) + " s is ");
    throw SimulationError(m.str());
  }
}

}  // namespace polydem
