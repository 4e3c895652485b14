// The Haff scenario (see haff.cpp for the physics and the kinetic-theory
// reference): N smooth discs of diameter 1 m at area fraction 0.07 in a
// periodic box, linear spring-dashpot with restitution e and collision time
// t_c = 5 ms, dt = t_c / steps_per_collision, elastic warm-up of about 5
// collisions per particle, then 5 Haff times of cooling, fitted with
// E0 / (1 + t/tau)^beta. Shared by the validation and its cost study.
#pragma once

#include "polydem/simulation/initial_state.hpp"
#include "polydem/simulation/system.hpp"
#include "support/decay_fit.hpp"
#include "support/homogeneity.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

namespace polydem::validation {

struct HaffRun {
  double tau_theory = 0;          // Enskog-Henderson [s]
  DecayFit fit;                   // beta, tau and their errors
  Series series;                  // E(t) [J]
  double fluct = 0;               // count variance / Poisson at the end
  double wall = 0, particle_steps = 0;
};

inline HaffRun run_haff(int n, double e, double steps_per_collision, std::uint64_t seed = 7) {
  const double sigma = 1.0, phi = 0.07, rho = 1.0, tc = 0.005, sv = 10.0;
  const double m = rho * M_PI * 0.25 * sigma * sigma, meff = 0.5 * m;
  const double g_sigma = (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi));
  // Linear law with collision time t_c and restitution e (closed form).
  const double g = -2.0 * std::log(e) / tc;
  const double w0sq = (M_PI / tc) * (M_PI / tc) + 0.25 * g * g;
  SystemParams sp;
  LinearDepthLaw::Params lp;
  lp.k_n = meff * w0sq;
  lp.gamma_n = g;
  sp.contact.normal = lp;
  sp.rotation = false;  // smooth discs: no torque, no angular work
  sp.dt = tc / steps_per_collision;
  sp.allow_unstable_dt = steps_per_collision < 10;  // the cost study's coarsest settings
  sp.neighbours.skin = 1.0;
  sp.guards.interval = 5000;
  const double side = std::sqrt(n * 0.25 * M_PI * sigma * sigma / phi);
  sp.box = Box::periodic(side, side);
  // Warm-up (paper section 3): random placement leaves the pair correlation
  // at contact below its equilibrium value, so the gas first runs
  // elastically for about 5 collisions per particle.
  const double nd = n / (side * side);
  SystemParams warm_params = sp;
  std::get<LinearDepthLaw::Params>(warm_params.contact.normal).gamma_n = 0.0;
  System warm(warm_params);
  warm.add_shape(Disc(0.5 * sigma), rho);
  GasParams gp;
  gp.seed = seed;
  gp.velocity_sigma = sv;
  add_random_gas(warm, std::vector<std::uint32_t>(static_cast<std::size_t>(n), 0), gp);
  const double omega0 = 2.0 * sigma * nd * g_sigma * std::sqrt(M_PI * (warm.translational_energy() / n) / m);
  warm.run(static_cast<std::uint64_t>(5.0 / omega0 / sp.dt));
  System s(sp);
  s.add_shape(Disc(0.5 * sigma), rho);
  const Particles& w = warm.particles();
  for (std::size_t i = 0; i < w.size(); ++i) s.add_particle(0, Pose(w.x[i], w.y[i], 0.0), Vec2(w.vx[i], w.vy[i]), 0.0);
  HaffRun r;
  const double t0 = s.translational_energy() / n;  // T0 = <m v^2/2>
  r.tau_theory = 2.0 / ((1.0 - e * e) * sigma * nd * g_sigma * std::sqrt(M_PI * t0 / m));
  const double t_end = 5.0 * r.tau_theory;
  const auto start = std::chrono::steady_clock::now();
  const auto steps = static_cast<std::uint64_t>(t_end / sp.dt);
  const std::uint64_t every = std::max<std::uint64_t>(1, steps / 200);
  for (std::uint64_t k = 0; k <= steps; ++k) {
    if (k % every == 0) {
      r.series.t.push_back(s.time());
      r.series.y.push_back(s.translational_energy());
    }
    s.step();
  }
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.particle_steps = double(n) * static_cast<double>(steps);
  // Homogeneity: counts in boxes of ~2 mean free paths against Poisson.
  r.fluct = count_variance_ratio(s, 2.0 / (2.0 * sigma * nd * g_sigma));
  r.fit = fit_decay(r.series, r.tau_theory, 2.0);
  return r;
}

}  // namespace polydem::validation
