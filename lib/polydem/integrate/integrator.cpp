#include "polydem/integrate/integrator.hpp"

#include "polydem/core/binary_io.hpp"
#include "polydem/core/error.hpp"
#include "polydem/core/openmp.hpp"
#include "polydem/core/permute.hpp"

#include <algorithm>
#include <cmath>

namespace polydem {

const char* to_string(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::gear_pc5: return "gear_pc5";
    case IntegratorKind::velocity_verlet: return "velocity_verlet";
    case IntegratorKind::semi_implicit_euler: return "semi_implicit_euler";
  }
  return "?";
}

std::unique_ptr<Integrator> make_integrator(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::gear_pc5: return std::make_unique<GearPC5>();
    case IntegratorKind::velocity_verlet: return std::make_unique<VelocityVerlet>();
    case IntegratorKind::semi_implicit_euler: return std::make_unique<SemiImplicitEuler>();
  }
  throw InvalidArgument("make_integrator: unknown integrator kind");
}

namespace {

// Gear's kernels for one coordinate of n particles: q (position), v
// (velocity), r2..r5 (scaled derivatives), in blocks of kBlock particles.
// Raw restrict pointers let the compiler vectorise (the arrays never
// alias). The block loops are orphaned OpenMP work-sharing loops: called
// inside System::step's parallel region they are split among its threads,
// called outside they run serially.
//
// Quiet blocks: a block whose r2..r5 are all exactly zero (free flight, which
// the corrector reaches exactly some tens of steps after a contact ends) is
// predicted by q += v dt alone and, when none of its forces is non-zero,
// needs no correction at all. That is the full scheme evaluated with zeros,
// so the result is bit-identical; it only skips reading and writing the
// history arrays, which dominate the memory traffic of a dilute gas.
constexpr std::size_t kBlock = GearPC5::kBlock;

// After a contact ends, the history decays by about five orders of
// magnitude per step, but round-off leaves a limit cycle of the smallest
// denormal (+-5e-324) that never reaches zero. History below kDeadHistory
// (scaled values [m or rad]) is therefore set to exact zero: its effect on
// any later position or velocity is beyond 80 orders of magnitude below
// round-off, and it makes free flight exactly x += v dt (quiet blocks,
// activity-aware stepping) about 25 steps after a contact.
constexpr double kDeadHistory = 1e-120;

inline void flush_dead_history(double& r2, double& r3, double& r4, double& r5) {
  const bool dead = std::abs(r2) < kDeadHistory && std::abs(r3) < kDeadHistory && std::abs(r4) < kDeadHistory &&
                    std::abs(r5) < kDeadHistory;
  r2 = dead ? 0.0 : r2;
  r3 = dead ? 0.0 : r3;
  r4 = dead ? 0.0 : r4;
  r5 = dead ? 0.0 : r5;
}

bool block_is_zero(std::size_t i0, std::size_t i1, const double* r2, const double* r3, const double* r4,
                   const double* r5) {
  bool zero = true;
  for (std::size_t i = i0; i < i1; ++i) zero &= (r2[i] == 0.0) & (r3[i] == 0.0) & (r4[i] == 0.0) & (r5[i] == 0.0);
  return zero;
}

void gear_predict(std::size_t n, std::pair<std::size_t, std::size_t> blocks, double* __restrict q,
                  double* __restrict v, double* __restrict r2, double* __restrict r3, double* __restrict r4,
                  double* __restrict r5, const std::uint8_t* __restrict quiet, double dt) {
  const double inv_dt = 1.0 / dt;
  for (std::size_t b = blocks.first; b < blocks.second; ++b) {
    const std::size_t i0 = b * kBlock, i1 = std::min(n, i0 + kBlock);
    if (quiet[b]) {
      for (std::size_t i = i0; i < i1; ++i) q[i] += v[i] * dt;
      continue;
    }
    for (std::size_t i = i0; i < i1; ++i) {
      q[i] += v[i] * dt + r2[i] + r3[i] + r4[i] + r5[i];
      v[i] += (2.0 * r2[i] + 3.0 * r3[i] + 4.0 * r4[i] + 5.0 * r5[i]) * inv_dt;
      r2[i] += 3.0 * r3[i] + 6.0 * r4[i] + 10.0 * r5[i];
      r3[i] += 4.0 * r4[i] + 10.0 * r5[i];
      r4[i] += 5.0 * r5[i];
    }
  }
}

// Gear's corrector for one coordinate, from force f and inverse mass w.
void gear_correct(std::size_t n, std::pair<std::size_t, std::size_t> blocks, double* __restrict q,
                  double* __restrict v, double* __restrict r2, double* __restrict r3, double* __restrict r4,
                  double* __restrict r5, const double* __restrict f, const double* __restrict w,
                  std::uint8_t* __restrict quiet, double dt) {
  const auto& c = GearPC5::kCorrector;
  const double inv_dt = 1.0 / dt, h2 = 0.5 * dt * dt;
  for (std::size_t b = blocks.first; b < blocks.second; ++b) {
    const std::size_t i0 = b * kBlock, i1 = std::min(n, i0 + kBlock);
    if (quiet[b]) {
      bool free = true;
      for (std::size_t i = i0; i < i1; ++i) free &= f[i] == 0.0;
      if (free) continue;  // delta = 0 for every particle: nothing changes
    }
    for (std::size_t i = i0; i < i1; ++i) {
      const double delta = h2 * (f[i] * w[i]) - r2[i];
      q[i] += c[0] * delta;
      v[i] += c[1] * delta * inv_dt;
      r2[i] += c[2] * delta;
      r3[i] += c[3] * delta;
      r4[i] += c[4] * delta;
      r5[i] += c[5] * delta;
      flush_dead_history(r2[i], r3[i], r4[i], r5[i]);
    }
    // Written only when it changes: a team's two threads own neighbouring
    // flags of one cache line, and a store at every step would bounce the
    // line between their cores (1.3-1.4x slower corrections on 2 threads).
    const std::uint8_t z = block_is_zero(i0, i1, r2, r3, r4, r5);
    if (quiet[b] != z) quiet[b] = z;
  }
}

}  // namespace

void GearPC5::reset(const Particles& p) {
  for (auto& coord : d_)
    for (auto& deriv : coord) deriv.assign(p.size(), 0.0);
  for (auto& q : quiet_) q.assign((p.size() + kBlock - 1) / kBlock, 1);
  dt_ = 0.0;
}

void GearPC5::refresh_quiet() {
  const std::size_t n = d_[0][0].size();
  for (std::size_t c = 0; c < 3; ++c) {
    quiet_[c].resize((n + kBlock - 1) / kBlock);
    const auto& r = d_[c];
    for (std::size_t b = 0; b < quiet_[c].size(); ++b)
      quiet_[c][b] = block_is_zero(b * kBlock, std::min(n, (b + 1) * kBlock), r[0].data(), r[1].data(), r[2].data(),
                                   r[3].data());
  }
}

double GearPC5::quiet_fraction() const {
  std::size_t q = 0, all = 0;
  for (const auto& c : quiet_) {
    for (std::uint8_t b : c) q += b;
    all += c.size();
  }
  return all ? static_cast<double>(q) / static_cast<double>(all) : 1.0;
}

void GearPC5::permute(std::span<const std::uint32_t> order) {
  std::vector<double> scratch;
  for (auto& coord : d_)
    for (auto& deriv : coord) permute_slots(deriv, order, scratch);  // not started yet: reset() sizes it
  refresh_quiet();
}

void GearPC5::save(std::ostream& out) const {
  binary::put(out, dt_);
  for (const auto& coord : d_)
    for (const auto& deriv : coord) binary::put(out, deriv);
}

void GearPC5::load(std::istream& in, std::size_t particles) {
  binary::get(in, dt_);
  for (auto& coord : d_)
    for (auto& deriv : coord) {
      binary::get(in, deriv, particles);
      if (deriv.size() != particles && !deriv.empty()) throw InvalidArgument("checkpoint: Gear history of the wrong length");
    }
  if (d_[0][0].size() == particles) refresh_quiet();
}

void GearPC5::set_derivatives(const Particles& p, std::size_t i, int coordinate, double dt,
                              const std::array<double, 4>& d) {
  require(coordinate >= 0 && coordinate < 3, "GearPC5::set_derivatives", "coordinate must be 0, 1 or 2");
  require(i < p.size(), "GearPC5::set_derivatives", "particle index out of range");
  if (d_[0][0].size() != p.size()) reset(p);
  dt_ = dt;
  double scale = dt;
  double fact = 1.0;
  for (int k = 0; k < 4; ++k) {
    scale *= dt;
    fact *= (k + 2);
    d_[static_cast<std::size_t>(coordinate)][static_cast<std::size_t>(k)][i] = d[static_cast<std::size_t>(k)] * scale / fact;
  }
  bool zero = true;
  for (double v : d) zero &= v == 0.0;
  if (!zero) quiet_[static_cast<std::size_t>(coordinate)][i / kBlock] = 0;  // refreshed by the next correction
}

void GearPC5::rescale(double dt) {
  if (dt_ != 0.0 && dt_ != dt) {
    // The scaled values refer to the old step: rescale r_k by (dt/dt_old)^k.
    const double s = dt / dt_;
    double f = s;
    for (int k = 0; k < 4; ++k) {
      f *= s;
      for (auto& coord : d_)
        for (double& v : coord[static_cast<std::size_t>(k)]) v *= f;
    }
  }
  dt_ = dt;
}

void GearPC5::prepare_step(const Particles& p, double dt) {
  if (d_[0][0].size() != p.size()) reset(p);
  rescale(dt);
}

// The coordinates' loops share out the same blocks, without a barrier
// (see the header: the caller waits where it must).
void GearPC5::predict(Particles& p, double dt, bool rotation) {
  if (!omp_in_parallel()) prepare_step(p, dt);
  const std::size_t n = p.size();
  const auto blocks = my_range((n + kBlock - 1) / kBlock);
  auto& X = d_[0];
  auto& Y = d_[1];
  gear_predict(n, blocks, p.x.data(), p.vx.data(), X[0].data(), X[1].data(), X[2].data(), X[3].data(),
               quiet_[0].data(), dt);
  gear_predict(n, blocks, p.y.data(), p.vy.data(), Y[0].data(), Y[1].data(), Y[2].data(), Y[3].data(),
               quiet_[1].data(), dt);
  if (rotation) {
    auto& T = d_[2];
    gear_predict(n, blocks, p.angle.data(), p.omega.data(), T[0].data(), T[1].data(), T[2].data(), T[3].data(),
                 quiet_[2].data(), dt);
  }
}

void GearPC5::correct(Particles& p, double dt, bool rotation) {
  const std::size_t n = p.size();
  const auto blocks = my_range((n + kBlock - 1) / kBlock);
  auto& X = d_[0];
  auto& Y = d_[1];
  gear_correct(n, blocks, p.x.data(), p.vx.data(), X[0].data(), X[1].data(), X[2].data(), X[3].data(), p.fx.data(),
               p.inv_mass.data(), quiet_[0].data(), dt);
  gear_correct(n, blocks, p.y.data(), p.vy.data(), Y[0].data(), Y[1].data(), Y[2].data(), Y[3].data(), p.fy.data(),
               p.inv_mass.data(), quiet_[1].data(), dt);
  if (rotation) {
    auto& T = d_[2];
    gear_correct(n, blocks, p.angle.data(), p.omega.data(), T[0].data(), T[1].data(), T[2].data(), T[3].data(),
                 p.torque.data(), p.inv_inertia.data(), quiet_[2].data(), dt);
  }
}

// The listed particles only, one at a time, with the arithmetic of the
// block kernels above (a quiet particle's terms are exact zeros there too).
// Inside a parallel region the team shares out the list.
void GearPC5::predict_some(Particles& p, double dt, bool rotation, std::span<const std::uint32_t> which) {
  if (!omp_in_parallel()) prepare_step(p, dt);
  const double inv_dt = 1.0 / dt;
  std::array<double*, 3> q{p.x.data(), p.y.data(), p.angle.data()}, v{p.vx.data(), p.vy.data(), p.omega.data()};
  const std::size_t coords = rotation ? 3 : 2, count = which.size();
  for (std::size_t c = 0; c < coords; ++c) {
    double *r2 = d_[c][0].data(), *r3 = d_[c][1].data(), *r4 = d_[c][2].data(), *r5 = d_[c][3].data();
#pragma omp for schedule(static) nowait
    for (std::size_t k = 0; k < count; ++k) {
      const std::uint32_t i = which[k];
      q[c][i] += v[c][i] * dt + r2[i] + r3[i] + r4[i] + r5[i];
      v[c][i] += (2.0 * r2[i] + 3.0 * r3[i] + 4.0 * r4[i] + 5.0 * r5[i]) * inv_dt;
      r2[i] += 3.0 * r3[i] + 6.0 * r4[i] + 10.0 * r5[i];
      r3[i] += 4.0 * r4[i] + 10.0 * r5[i];
      r4[i] += 5.0 * r5[i];
    }
  }
#pragma omp barrier
}

void GearPC5::correct_some(Particles& p, double dt, bool rotation, std::span<const std::uint32_t> which) {
  const auto& c = kCorrector;
  const double inv_dt = 1.0 / dt, h2 = 0.5 * dt * dt;
  std::array<double*, 3> q{p.x.data(), p.y.data(), p.angle.data()}, v{p.vx.data(), p.vy.data(), p.omega.data()};
  std::array<const double*, 3> f{p.fx.data(), p.fy.data(), p.torque.data()},
      w{p.inv_mass.data(), p.inv_mass.data(), p.inv_inertia.data()};
  const std::size_t coords = rotation ? 3 : 2, count = which.size();
  for (std::size_t k = 0; k < coords; ++k) {
    double *r2 = d_[k][0].data(), *r3 = d_[k][1].data(), *r4 = d_[k][2].data(), *r5 = d_[k][3].data();
#pragma omp for schedule(static) nowait
    for (std::size_t m = 0; m < count; ++m) {
      const std::uint32_t i = which[m];
      const double delta = h2 * (f[k][i] * w[k][i]) - r2[i];
      q[k][i] += c[0] * delta;
      v[k][i] += c[1] * delta * inv_dt;
      r2[i] += c[2] * delta;
      r3[i] += c[3] * delta;
      r4[i] += c[4] * delta;
      r5[i] += c[5] * delta;
      flush_dead_history(r2[i], r3[i], r4[i], r5[i]);
    }
#pragma omp single nowait
    for (const std::uint32_t i : which) quiet_[k][i / kBlock] = 0;  // refreshed by a whole correction
  }
#pragma omp barrier
}

bool GearPC5::at_rest(std::size_t i) const {
  if (i >= d_[0][0].size()) return true;  // no history yet
  for (const auto& coord : d_)
    for (const auto& deriv : coord)
      if (deriv[i] != 0.0) return false;
  return true;
}

// Velocity Verlet: the forces of the previous step (still in fx, fy, torque)
// give the first half kick; the forces at the new positions the second.
void VelocityVerlet::prepare_step(const Particles& p, double) {
  hvx_.resize(p.size());
  hvy_.resize(p.size());
  homega_.resize(p.size());
}

void VelocityVerlet::predict(Particles& p, double dt, bool rotation) {
  if (!omp_in_parallel()) prepare_step(p, dt);
  const auto [i0, i1] = my_range(p.size());
  const double h = 0.5 * dt;
  for (std::size_t i = i0; i < i1; ++i) {
    const double ax = p.fx[i] * p.inv_mass[i], ay = p.fy[i] * p.inv_mass[i];
    hvx_[i] = p.vx[i] + h * ax;
    hvy_[i] = p.vy[i] + h * ay;
    p.x[i] += dt * hvx_[i];
    p.y[i] += dt * hvy_[i];
    p.vx[i] = hvx_[i] + h * ax;  // extrapolated for the force pass
    p.vy[i] = hvy_[i] + h * ay;
  }
  if (rotation) {
    for (std::size_t i = i0; i < i1; ++i) {
      const double al = p.torque[i] * p.inv_inertia[i];
      homega_[i] = p.omega[i] + h * al;
      p.angle[i] += dt * homega_[i];
      p.omega[i] = homega_[i] + h * al;
    }
  }
}

void VelocityVerlet::correct(Particles& p, double dt, bool rotation) {
  const auto [i0, i1] = my_range(p.size());
  const double h = 0.5 * dt;
  for (std::size_t i = i0; i < i1; ++i) {
    p.vx[i] = hvx_[i] + h * p.fx[i] * p.inv_mass[i];
    p.vy[i] = hvy_[i] + h * p.fy[i] * p.inv_mass[i];
  }
  if (rotation) {
    for (std::size_t i = i0; i < i1; ++i) p.omega[i] = homega_[i] + h * p.torque[i] * p.inv_inertia[i];
  }
}

void VelocityVerlet::predict_some(Particles& p, double dt, bool rotation, std::span<const std::uint32_t> which) {
  if (!omp_in_parallel()) prepare_step(p, dt);
  const double h = 0.5 * dt;
  const std::size_t count = which.size();
#pragma omp for schedule(static)
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t i = which[k];
    const double ax = p.fx[i] * p.inv_mass[i], ay = p.fy[i] * p.inv_mass[i];
    hvx_[i] = p.vx[i] + h * ax;
    hvy_[i] = p.vy[i] + h * ay;
    p.x[i] += dt * hvx_[i];
    p.y[i] += dt * hvy_[i];
    p.vx[i] = hvx_[i] + h * ax;
    p.vy[i] = hvy_[i] + h * ay;
    if (rotation) {
      const double al = p.torque[i] * p.inv_inertia[i];
      homega_[i] = p.omega[i] + h * al;
      p.angle[i] += dt * homega_[i];
      p.omega[i] = homega_[i] + h * al;
    }
  }
}

void VelocityVerlet::correct_some(Particles& p, double dt, bool rotation, std::span<const std::uint32_t> which) {
  const double h = 0.5 * dt;
  const std::size_t count = which.size();
#pragma omp for schedule(static)
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t i = which[k];
    p.vx[i] = hvx_[i] + h * p.fx[i] * p.inv_mass[i];
    p.vy[i] = hvy_[i] + h * p.fy[i] * p.inv_mass[i];
    if (rotation) p.omega[i] = homega_[i] + h * p.torque[i] * p.inv_inertia[i];
  }
}

void SemiImplicitEuler::correct_some(Particles& p, double dt, bool rotation, std::span<const std::uint32_t> which) {
  const std::size_t count = which.size();
#pragma omp for schedule(static)
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t i = which[k];
    p.vx[i] += dt * p.fx[i] * p.inv_mass[i];
    p.vy[i] += dt * p.fy[i] * p.inv_mass[i];
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
    if (rotation) {
      p.omega[i] += dt * p.torque[i] * p.inv_inertia[i];
      p.angle[i] += dt * p.omega[i];
    }
  }
}

void SemiImplicitEuler::correct(Particles& p, double dt, bool rotation) {
  const auto [i0, i1] = my_range(p.size());
  for (std::size_t i = i0; i < i1; ++i) {
    p.vx[i] += dt * p.fx[i] * p.inv_mass[i];
    p.vy[i] += dt * p.fy[i] * p.inv_mass[i];
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
  }
  if (rotation) {
    for (std::size_t i = i0; i < i1; ++i) {
      p.omega[i] += dt * p.torque[i] * p.inv_inertia[i];
      p.angle[i] += dt * p.omega[i];
    }
  }
}

}  // namespace polydem
