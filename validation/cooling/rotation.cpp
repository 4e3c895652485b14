// Validation: rotation of rough particles in the homogeneous cooling state.
//
// Rough particles with a constant normal restitution exchange energy between
// translation and rotation at every collision; after a transient the ratio
// R/E of rotational to translational kinetic energy settles to a plateau and
// both decay with Haff's exponent, R(t), E(t) ~ t^-2 (Huthmann & Zippelius,
// Phys. Rev. E 56, R6275 (1997); Luding, Huthmann, McNamara & Zippelius,
// Phys. Rev. E 58, 3416 (1998)). The paper reports R ~ t^-2 for every shape
// (section 3, fig. 6).
//
// Two gases, both at area fraction 0.07 in a periodic box, started without
// spin (R = 0) after an elastic, frictionless warm-up of 5 collisions per
// particle:
//  - discs of diameter 1 m, linear spring-dashpot (e = 0.9, t_c = 5 ms),
//    Cundall-Strack friction with k_t = 2/7 k_n, gamma_T = gamma_N, mu = 0.5;
//  - regular hexagons of circumradius 0.6 m with the paper's area law
//    (k_n and gamma_N set for e = 0.9 and t_c = 5 ms face-on) and the same
//    friction. Vertex contacts follow F ~ delta^2 and restitute differently,
//    so the hexagons' exponents are expected near, not at, 2.
// Each gas runs 5 Haff times (the discs: the mean of 4 gases from 4 seeds;
// the hexagons: one); fits E0 / (1 + t/tau)^beta (gsl_multifit_nlinear)
// to E and to R over t >= tau_E (after the transient; tau_E from a first
// fit of E over the whole run, which the transient pulls to beta = 1.87).
// Required for the discs: |beta - 2| <= 2 sd + 0.1 for E and R, and a
// plateau: R/E over the last half of the run within 15% of its mean (the
// scatter of a finite gas). Reported for the hexagons.
//
// Usage: validate_rotation [markdown-file]
#include "polydem/geometry/shapes.hpp"
#include "polydem/simulation/initial_state.hpp"
#include "polydem/simulation/system.hpp"
#include "support/decay_fit.hpp"
#include "support/report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using namespace polydem;
using namespace polydem::validation;

namespace {

struct Outcome {
  Series e, r, ratio;
  DecayFit fe, fr;
  double plateau_mean = 0, plateau_spread = 0, wall = 0, particle_steps = 0;
};

// `members` gases from warm-up seeds 5, 6, ...: E(t) and R(t) are their
// means at common times (one gas's exponent scatters by about 0.06 from
// seed to seed, the fits' own errors are a tenth of that).
Outcome run_gas(const Shape& shape, const ContactModel& model, double dt, int n, int members) {
  const double phi = 0.07, areal = 1.0, sv = 10.0;
  const double side = std::sqrt(n * shape.area() / phi);
  SystemParams warm_p;
  warm_p.box = Box::periodic(side, side);
  warm_p.contact.normal = model.normal;
  std::visit([](auto& p) {
    if constexpr (requires { p.gamma_n; }) p.gamma_n = 0.0;
  }, warm_p.contact.normal);
  warm_p.dt = dt;
  warm_p.neighbours.skin = 1.0;
  warm_p.guards.interval = 5000;
  SystemParams sp = warm_p;
  sp.contact = model;
  std::vector<System> gases;
  double omega = 0.0;  // the members' mean collision rate per particle in the warm-up [1/s]
  for (int m = 0; m < members; ++m) {
    System warm(warm_p);
    warm.add_shape(shape, areal);
    GasParams gp;
    gp.seed = 5 + static_cast<std::uint64_t>(m);
    gp.velocity_sigma = sv;
    add_random_gas(warm, std::vector<std::uint32_t>(static_cast<std::size_t>(n), 0), gp);
    while (2.0 * static_cast<double>(warm.collisions()) / n < 5.0) warm.step();
    System& s = gases.emplace_back(sp);
    s.add_shape(shape, areal);
    const Particles& w = warm.particles();
    for (std::size_t i = 0; i < w.size(); ++i) s.add_particle(0, Pose(w.x[i], w.y[i], w.angle[i]), Vec2(w.vx[i], w.vy[i]), 0.0);
    omega += 2.0 * static_cast<double>(warm.collisions()) / n / warm.time() / members;
  }
  // Size the run from the measured collision rate of the warm-up and the
  // Haff time of constant restitution e = 0.9: tau = 2 / ((1 - e^2) omega / 2).
  const double tau = 4.0 / ((1.0 - 0.81) * omega);
  const double t_end = 5.0 * tau;
  Outcome o;
  const auto steps = static_cast<std::uint64_t>(t_end / dt);
  const std::uint64_t every = std::max<std::uint64_t>(1, steps / 250);
  const auto start = std::chrono::steady_clock::now();
  for (System& s : gases) {
    std::size_t row = 0;
    for (std::uint64_t k = 0; k <= steps; ++k) {
      if (k % every == 0 && k > 0) {
        const double e = s.translational_energy() / n / members, r = s.rotational_energy() / n / members;
        if (row == o.e.t.size()) {
          for (Series* x : {&o.e, &o.r}) {
            x->t.push_back(s.time());
            x->y.push_back(0.0);
          }
        }
        o.e.y[row] += e;
        o.r.y[row] += r;
        ++row;
      }
      s.step();
    }
  }
  for (std::size_t k = 0; k < o.e.t.size(); ++k) {
    o.ratio.t.push_back(o.e.t[k]);
    o.ratio.y.push_back(o.r.y[k] / o.e.y[k]);
  }
  o.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  o.particle_steps = double(n) * static_cast<double>(steps) * members;
  // Both after the transient (t >= tau_E of a fit over the whole run): while
  // R/E climbs from 0 to its plateau, translation feeds rotation and E's
  // decay is slower than Haff's.
  const DecayFit whole = fit_decay(o.e, tau, 2.0);
  const double t_from = whole.ok ? whole.tau : tau;
  o.fe = fit_decay(o.e, tau, 2.0, t_from);
  o.fr = fit_decay(o.r, tau, 2.0, t_from);
  double lo = INFINITY, hi = 0.0, sum = 0.0;
  int cnt = 0;
  for (std::size_t k = o.ratio.t.size() / 2; k < o.ratio.t.size(); ++k) {
    lo = std::min(lo, o.ratio.y[k]);
    hi = std::max(hi, o.ratio.y[k]);
    sum += o.ratio.y[k];
    ++cnt;
  }
  o.plateau_mean = sum / cnt;
  o.plateau_spread = (hi - lo) / (2.0 * o.plateau_mean);
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const double tc = 0.005, e = 0.9, g = -2.0 * std::log(e) / tc, w0sq = (M_PI / tc) * (M_PI / tc) + 0.25 * g * g;
    Report rep("Rough particles: R/E plateau and R, E ~ t^-2 (fits with gsl_multifit_nlinear)",
               {"gas", "quantity", "expected", "measured +- 1 sd", "rel. error", "tolerance", "wall [s]", "particle-steps"});
    std::string stem = argc > 1 ? std::string(argv[1]).substr(0, std::string(argv[1]).size() - 3) : "";
    for (const bool discs : {true, false}) {
      const Shape shape = discs ? Shape(Disc(0.5)) : Shape(regular_polygon(6, 0.6));
      const double meff = 0.5 * shape.area();  // areal density 1
      ContactModel model;
      double kn_contact;  // stiffness of the contact [N/m]
      if (discs) {
        LinearDepthLaw::Params lp;
        lp.k_n = meff * w0sq;
        lp.gamma_n = g;
        model.normal = lp;
        kn_contact = lp.k_n;
      } else {
        const double side = 0.6;  // a regular hexagon's side equals its circumradius
        AreaLaw::Params ap;
        ap.k_n = meff * w0sq / side;
        ap.gamma_n = g;
        model.normal = ap;
        kn_contact = ap.k_n * side;
      }
      model.tangential = CundallStrack::Params{2.0 / 7.0 * kn_contact, g, 0.5};
      const Outcome o = run_gas(shape, model, tc / 50.0, discs ? 2000 : 1500, discs ? 4 : 1);
      const std::string name = discs ? "discs" : "hexagons";
      const double tol = 0.1;
      const bool be = o.fe.ok && std::abs(o.fe.beta - 2.0) <= 2.0 * o.fe.beta_err + tol;
      const bool br = o.fr.ok && std::abs(o.fr.beta - 2.0) <= 2.0 * o.fr.beta_err + tol;
      const bool plateau = o.plateau_spread <= 0.15;
      const std::string ps = fmt("%.3g", o.particle_steps);
      rep.row({name, "beta of E (t >= tau_E)", "2", fmt("%.4f", o.fe.beta) + fmt(" +- %.4f", o.fe.beta_err), fmt("%.2e", o.fe.beta / 2 - 1),
               discs ? "2 sd + 0.1" : "reported", fmt("%.1f", o.wall), ps},
              be || !discs);
      rep.row({name, "beta of R (t >= tau_E)", "2", fmt("%.4f", o.fr.beta) + fmt(" +- %.4f", o.fr.beta_err),
               fmt("%.2e", o.fr.beta / 2 - 1), discs ? "2 sd + 0.1" : "reported", "-", "-"},
              br || !discs);
      rep.row({name, "R/E plateau (last half)", "constant", fmt("%.4f", o.plateau_mean) + fmt(" +- %.1f%%", 100 * o.plateau_spread),
               "-", discs ? "15%" : "reported", "-", "-"},
              plateau || !discs);
      if (!stem.empty())
        rep.figure(plot_decay(stem + "-" + name, "rough " + name + ": E and R per particle [J]",
                              {{"E (translation)", &o.e, &o.fe}, {"R (rotation)", &o.r, &o.fr}}),
                   name + ": E(t), R(t) and their fits");
    }
    rep.print();
    if (argc > 1) rep.write_markdown(argv[1]);
    std::printf("\n%s\n", rep.all_pass() ? "validation passed" : "VALIDATION FAILED");
    return rep.all_pass() ? 0 : 1;
  } catch (const std::exception& e) {
    std::printf("validate_rotation: %s\nVALIDATION FAILED\n", e.what());
    return 1;
  }
}
