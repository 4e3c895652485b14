#include "polydem/integrate/integrator.hpp"

#include "polydem/core/binary_io.hpp"
#include "polydem/core/error.hpp"
#include "polydem/core/permute.hpp"

#include <algorithm>
#include <cmath>

// A loop whose iterations touch disjoint elements: GCC vectorises it
// without proving that the arrays do not alias (ivdep). Clang is left to
// its own checks: a forced vectorisation that it cannot do is an error
// under -Werror (the instrumented fuzzing build).
#if defined(__GNUC__) && !defined(__clang__)
#define POLYDEM_IVDEP _Pragma("GCC ivdep")
#else
#define POLYDEM_IVDEP
#endif

namespace polydem {

namespace {
// Every scheme's names, in one table: what to_string() and short_name()
// give and what integrator_named() reads.
struct SchemeNames {
  IntegratorKind kind;
  const char* name;
  const char* short_name;
};
constexpr SchemeNames kSchemes[] = {
    {IntegratorKind::gear_pc5, "gear_pc5", "gear"},
    {IntegratorKind::velocity_verlet, "velocity_verlet", "verlet"},
    {IntegratorKind::semi_implicit_euler, "semi_implicit_euler", "euler"},
};
}  // namespace

const char* to_string(IntegratorKind k) {
  for (const SchemeNames& s : kSchemes)
    if (s.kind == k) return s.name;
  return "?";
}

const char* short_name(IntegratorKind k) {
  for (const SchemeNames& s : kSchemes)
    if (s.kind == k) return s.short_name;
  return "?";
}

std::optional<IntegratorKind> integrator_named(std::string_view name) {
  for (const SchemeNames& s : kSchemes)
    if (name == s.short_name) return s.kind;
  return std::nullopt;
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

// Gear's kernels for one coordinate: q (position), v (velocity), r2..r5
// (scaled derivatives). Raw restrict pointers let the compiler vectorise
// the runs of blocks (the arrays never alias).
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

// The one predictor and the one corrector, for particle i of one
// coordinate (inlined into the loops over runs of blocks and over lists).
[[gnu::always_inline]] inline void predict_at(std::size_t i, double* __restrict q, double* __restrict v,
                                              double* __restrict r2, double* __restrict r3, double* __restrict r4,
                                              double* __restrict r5, double dt, double inv_dt) {
  q[i] += v[i] * dt + r2[i] + r3[i] + r4[i] + r5[i];
  v[i] += (2.0 * r2[i] + 3.0 * r3[i] + 4.0 * r4[i] + 5.0 * r5[i]) * inv_dt;
  r2[i] += 3.0 * r3[i] + 6.0 * r4[i] + 10.0 * r5[i];
  r3[i] += 4.0 * r4[i] + 10.0 * r5[i];
  r4[i] += 5.0 * r5[i];
}

// From force f and inverse mass w: D = a dt^2/2 - r_2(predicted), added
// to each r_k with weight c_k.
[[gnu::always_inline]] inline void correct_at(std::size_t i, double* __restrict q, double* __restrict v,
                                              double* __restrict r2, double* __restrict r3, double* __restrict r4,
                                              double* __restrict r5, const double* __restrict f,
                                              const double* __restrict w, double h2, double inv_dt) {
  const auto& c = GearPC5::kCorrector;
  const double delta = h2 * (f[i] * w[i]) - r2[i];
  q[i] += c[0] * delta;
  v[i] += c[1] * delta * inv_dt;
  r2[i] += c[2] * delta;
  r3[i] += c[3] * delta;
  r4[i] += c[4] * delta;
  r5[i] += c[5] * delta;
  flush_dead_history(r2[i], r3[i], r4[i], r5[i]);
}

// One coordinate's arrays (x, y or angle), and the force and inverse mass
// that drive it.
struct Column {
  double *q, *v, *r2, *r3, *r4, *r5;
  const double *f, *w;
};

// Runs of blocks: a quiet block is predicted by q += v dt alone.
void predict_run(std::size_t n, std::size_t b0, std::size_t b1, double* __restrict q, double* __restrict v,
                 double* __restrict r2, double* __restrict r3, double* __restrict r4, double* __restrict r5,
                 const std::uint8_t* __restrict quiet, double dt) {
  const double inv_dt = 1.0 / dt;
  for (std::size_t b = b0; b < b1; ++b) {
    const std::size_t i0 = b * kBlock, i1 = std::min(n, i0 + kBlock);
    if (quiet[b]) {
      for (std::size_t i = i0; i < i1; ++i) q[i] += v[i] * dt;
      continue;
    }
    // No particle's arrays alias another's: vectorise across the block.
    POLYDEM_IVDEP
    for (std::size_t i = i0; i < i1; ++i) predict_at(i, q, v, r2, r3, r4, r5, dt, inv_dt);
  }
}

// Runs of blocks: a quiet block with no force needs no correction at all.
void correct_run(std::size_t n, std::size_t b0, std::size_t b1, double* __restrict q, double* __restrict v,
                 double* __restrict r2, double* __restrict r3, double* __restrict r4, double* __restrict r5,
                 const double* __restrict f, const double* __restrict w, std::uint8_t* __restrict quiet, double dt) {
  const double inv_dt = 1.0 / dt, h2 = 0.5 * dt * dt;
  for (std::size_t b = b0; b < b1; ++b) {
    const std::size_t i0 = b * kBlock, i1 = std::min(n, i0 + kBlock);
    if (quiet[b]) {
      bool free = true;
      for (std::size_t i = i0; i < i1; ++i) free &= f[i] == 0.0;
      if (free) continue;  // delta = 0 for every particle: nothing changes
    }
    POLYDEM_IVDEP
    for (std::size_t i = i0; i < i1; ++i) correct_at(i, q, v, r2, r3, r4, r5, f, w, h2, inv_dt);
    // Written only when it changes: a team's two threads own neighbouring
    // flags of one cache line, and a store at every step would bounce the
    // line between their cores (1.3-1.4x slower corrections on 2 threads).
    const std::uint8_t z = block_is_zero(i0, i1, r2, r3, r4, r5);
    if (quiet[b] != z) quiet[b] = z;
  }
}

// Lists (activity-aware stepping): every listed particle through the full
// scheme (a quiet particle's terms are exact zeros there too).
void predict_list(std::span<const std::uint32_t> which, const Column& c, double dt) {
  const double inv_dt = 1.0 / dt;
  for (const std::uint32_t i : which) predict_at(i, c.q, c.v, c.r2, c.r3, c.r4, c.r5, dt, inv_dt);
}

void correct_list(std::span<const std::uint32_t> which, const Column& c, double dt) {
  const double inv_dt = 1.0 / dt, h2 = 0.5 * dt * dt;
  for (const std::uint32_t i : which) correct_at(i, c.q, c.v, c.r2, c.r3, c.r4, c.r5, c.f, c.w, h2, inv_dt);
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

void GearPC5::for_each_slot_array(const std::function<void(std::vector<double>&)>& f) {
  for (auto& coord : d_)
    for (auto& deriv : coord) f(deriv);
}

void GearPC5::slots_changed(std::size_t i) {
  const std::size_t n = d_[0][0].size();
  if (i == SIZE_MAX) {
    refresh_quiet();
    return;
  }
  const std::size_t b = i / kBlock;
  for (std::size_t c = 0; c < 3; ++c) {
    if (b >= quiet_[c].size()) continue;
    const auto& r = d_[c];
    quiet_[c][b] = block_is_zero(b * kBlock, std::min(n, (b + 1) * kBlock), r[0].data(), r[1].data(), r[2].data(),
                                 r[3].data());
  }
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

void GearPC5::prepare_step(const Particles& p, double dt, bool listed) {
  if (d_[0][0].size() != p.size()) reset(p);
  rescale(dt);
  // Lists do not keep the quiet flags of the blocks they touch; runs need
  // them right.
  if (listed) quiet_stale_ = true;
  else if (quiet_stale_) refresh_quiet();
}

namespace {
// Coordinate k's arrays: 0 x, 1 y, 2 angle.
Column column(Particles& p, std::array<std::array<std::vector<double>, 4>, 3>& d, std::size_t k) {
  double* q[3] = {p.x.data(), p.y.data(), p.angle.data()};
  double* v[3] = {p.vx.data(), p.vy.data(), p.omega.data()};
  const double* f[3] = {p.fx.data(), p.fy.data(), p.torque.data()};
  const double* w[3] = {p.inv_mass.data(), p.inv_mass.data(), p.inv_inertia.data()};
  return {q[k], v[k], d[k][0].data(), d[k][1].data(), d[k][2].data(), d[k][3].data(), f[k], w[k]};
}
}  // namespace

void GearPC5::predict(Particles& p, const Selection& which, double dt, bool rotation) {
  const std::size_t n = p.size(), coords = rotation ? 3 : 2;
  for (std::size_t k = 0; k < coords; ++k) {
    const Column c = column(p, d_, k);
    if (which.listed) predict_list(which.list, c, dt);
    else
      predict_run(n, which.begin / kBlock, (which.end + kBlock - 1) / kBlock, c.q, c.v, c.r2, c.r3, c.r4, c.r5,
                  quiet_[k].data(), dt);
  }
}

void GearPC5::correct(Particles& p, const Selection& which, double dt, bool rotation) {
  const std::size_t n = p.size(), coords = rotation ? 3 : 2;
  for (std::size_t k = 0; k < coords; ++k) {
    const Column c = column(p, d_, k);
    if (which.listed) correct_list(which.list, c, dt);
    else
      correct_run(n, which.begin / kBlock, (which.end + kBlock - 1) / kBlock, c.q, c.v, c.r2, c.r3, c.r4, c.r5, c.f,
                  c.w, quiet_[k].data(), dt);
  }
}

void GearPC5::initialize(const Particles& p, double dt, bool rotation) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    set_derivatives(p, i, 0, dt, {p.fx[i] * p.inv_mass[i], 0, 0, 0});
    set_derivatives(p, i, 1, dt, {p.fy[i] * p.inv_mass[i], 0, 0, 0});
    if (rotation) set_derivatives(p, i, 2, dt, {p.torque[i] * p.inv_inertia[i], 0, 0, 0});
  }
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
void VelocityVerlet::prepare_step(const Particles& p, double, bool) {
  hvx_.resize(p.size());
  hvy_.resize(p.size());
  homega_.resize(p.size());
}

void VelocityVerlet::permute(std::span<const std::uint32_t> order) {
  std::vector<double> scratch;
  for (auto* v : {&hvx_, &hvy_, &homega_}) permute_slots(*v, order, scratch);  // unsized arrays are left alone
}

namespace {
// Calls f(i) for every selected slot.
template <class F>
void for_each(const Selection& which, F&& f) {
  if (which.listed) {
    for (const std::uint32_t i : which.list) f(i);
  } else {
    for (std::size_t i = which.begin; i < which.end; ++i) f(i);
  }
}
}  // namespace

void VelocityVerlet::predict(Particles& p, const Selection& which, double dt, bool rotation) {
  const double h = 0.5 * dt;
  for_each(which, [&](std::size_t i) {
    const double ax = p.fx[i] * p.inv_mass[i], ay = p.fy[i] * p.inv_mass[i];
    hvx_[i] = p.vx[i] + h * ax;
    hvy_[i] = p.vy[i] + h * ay;
    p.x[i] += dt * hvx_[i];
    p.y[i] += dt * hvy_[i];
    p.vx[i] = hvx_[i] + h * ax;  // extrapolated for the force pass
    p.vy[i] = hvy_[i] + h * ay;
  });
  if (rotation) {
    for_each(which, [&](std::size_t i) {
      const double al = p.torque[i] * p.inv_inertia[i];
      homega_[i] = p.omega[i] + h * al;
      p.angle[i] += dt * homega_[i];
      p.omega[i] = homega_[i] + h * al;
    });
  }
}

void VelocityVerlet::correct(Particles& p, const Selection& which, double dt, bool rotation) {
  const double h = 0.5 * dt;
  for_each(which, [&](std::size_t i) {
    p.vx[i] = hvx_[i] + h * p.fx[i] * p.inv_mass[i];
    p.vy[i] = hvy_[i] + h * p.fy[i] * p.inv_mass[i];
  });
  if (rotation) for_each(which, [&](std::size_t i) { p.omega[i] = homega_[i] + h * p.torque[i] * p.inv_inertia[i]; });
}

void SemiImplicitEuler::correct(Particles& p, const Selection& which, double dt, bool rotation) {
  for_each(which, [&](std::size_t i) {
    p.vx[i] += dt * p.fx[i] * p.inv_mass[i];
    p.vy[i] += dt * p.fy[i] * p.inv_mass[i];
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
  });
  if (rotation) {
    for_each(which, [&](std::size_t i) {
      p.omega[i] += dt * p.torque[i] * p.inv_inertia[i];
      p.angle[i] += dt * p.omega[i];
    });
  }
}

}  // namespace polydem
