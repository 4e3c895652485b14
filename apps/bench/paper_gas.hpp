// The paper's gas as the benchmarks build it: N rectangles 1 x d at area
// fraction phi in a periodic (or walled) square box, the area law with
// k_n = 400 N/m^2, the Cundall-Strack spring (k_t = 40 N/m, gamma_T =
// gamma_N / 3, mu = 0.25), Gear PC5, an areal density chosen so that a
// face-on collision lasts t_c, dt = t_c / 50, Gaussian velocities of 1 m/s
// per component and spins of 0.5 rad/s, seed 42.
#pragma once

#include "polydem/geometry/shapes.hpp"
#include "polydem/simulation/initial_state.hpp"
#include "polydem/simulation/state_hash.hpp"
#include "polydem/simulation/system.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

namespace polydem::bench {

struct PaperGas {
  int n = 3000;
  double aspect = 5.0, phi = 0.07;
  double tc = 1e-3;       // face-on collision time [s]
  double gamma_n = 1.0;   // [1/s]
  bool friction = true, rotation = true, walls = false, reorder = true;
  int threads = 1;
  bool balance = true;  // team_balance_every: the default, or 0 (equal shares)
  bool choose = true;   // team_probe_every: the default (team or one thread, whichever is faster), or 0 (always the team)
  Stepping stepping = Stepping::brute_force;
  std::uint64_t seed = 42;
  bool part = false;  // a part with none of the particles (System::make_part), for the ranks other than 0
};

inline System make_paper_gas(const PaperGas& g) {
  SystemParams sp;
  AreaLaw::Params law;
  law.k_n = 4e2;
  law.gamma_n = g.gamma_n;
  sp.contact.normal = law;
  // Face-on stiffness k_n d; m_eff = rho d / 2; omega0 = pi / t_c.
  const double omega0 = M_PI / g.tc;
  const double rho = 2.0 * law.k_n / (omega0 * omega0);
  if (g.friction) sp.contact.tangential = CundallStrack::Params{0.1 * law.k_n * 1.0, law.gamma_n / 3.0, 0.25};
  sp.rotation = g.rotation;
  sp.threads.count = g.threads;
  if (!g.balance) sp.threads.balance_every = 0;
  if (!g.choose) sp.threads.probe_every = 0;
  if (!g.reorder) sp.neighbours.reorder_every = 0;
  sp.stepping = g.stepping;
  sp.dt = g.tc / 50.0;
  sp.neighbours.skin = 0.5;
  System probe(sp);
  const std::uint32_t s0 = probe.add_shape(paper_rectangle(g.aspect), rho);
  const std::vector<std::uint32_t> shapes(static_cast<std::size_t>(g.n), s0);
  const double L = box_side_for(probe, shapes, g.phi);
  sp.box = g.walls ? Box::walls(L, L) : Box::periodic(L, L);
  System s(sp);
  s.add_shape(paper_rectangle(g.aspect), rho);
  if (g.part) {
    s.make_part(shapes.size());
    return s;
  }
  GasParams gp;
  gp.seed = g.seed;
  gp.velocity_sigma = 1.0;
  gp.angular_velocity_sigma = 0.5;
  add_random_gas(s, shapes, gp);
  return s;
}

}  // namespace polydem::bench
