// Integrators: advance Particles by one step around one force evaluation.
//
// Each step is predict -> (forces are computed by the caller) -> correct.
// Translation and, when `rotation` is on, the angle are integrated; with it
// off, angles and angular velocities are left untouched (no angular work).
// predict and correct may be called by every thread of an OpenMP parallel
// region (they share out the particles) or outside one (serially); every
// particle is updated on its own, so the results do not depend on the
// number of threads. Inside a region, call prepare_step() once before it
// (serially): it sizes the scheme's scratch and rescales its history, which
// predict() does by itself when called outside a region. predict and
// correct share out blocks of block() consecutive particles, each thread a
// contiguous run of them (equal runs, or those of the TeamShare given with
// set_share(), which may follow the threads' speeds), and end without a
// barrier: a caller that then works on the same runs needs none, and one
// that reads other threads' particles must wait at a barrier first.
#pragma once

#include "polydem/core/team_share.hpp"
#include "polydem/state/particles.hpp"

#include <array>
#include <iosfwd>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace polydem {

enum class IntegratorKind : std::uint8_t {
  gear_pc5,             ///< Gear 5th-order predictor-corrector (paper section 2)
  velocity_verlet,      ///< kick-drift-kick, second order, symplectic
  semi_implicit_euler,  ///< v += a dt, then x += v dt; first order, symplectic
};

const char* to_string(IntegratorKind k);

class Integrator {
 public:
  virtual ~Integrator() = default;
  /// The serial part of a step of dt [s]: sizing and rescaling. Must run
  /// before predict() when that is called inside an OpenMP parallel region.
  virtual void prepare_step(const Particles& /*p*/, double /*dt*/) {}
  /// Moves positions (and velocities) to the state the forces are evaluated at.
  virtual void predict(Particles& p, double dt, bool rotation) = 0;
  /// Uses the forces (fx, fy, torque) evaluated at the predicted state.
  virtual void correct(Particles& p, double dt, bool rotation) = 0;
  /// predict and correct share out the particles in blocks of this many.
  virtual std::size_t block() const { return 1; }
  /// The shares of a team's threads in predict and correct (nullptr: equal
  /// runs). Kept by the caller, which must not change it during a step.
  void set_share(const TeamShare* share) { share_ = share; }
  /// predict and correct for the listed particles only (activity-aware
  /// stepping: the others are in free flight and advanced exactly by the
  /// caller). Per particle, the same arithmetic as predict and correct.
  virtual void predict_some(Particles& p, double dt, bool rotation, std::span<const std::uint32_t> which) = 0;
  virtual void correct_some(Particles& p, double dt, bool rotation, std::span<const std::uint32_t> which) = 0;
  /// Whether particle i carries no history beyond its position and
  /// velocity, so that with zero force its next steps are exactly
  /// x += v dt (Gear: the scaled derivatives 2..5 all zero).
  virtual bool at_rest(std::size_t /*i*/) const { return true; }
  /// Called when particles are added or velocities are set from outside:
  /// forgets any derivative history.
  virtual void reset(const Particles& p) = 0;
  /// Follows Particles::permute (called between steps): per-particle history
  /// moves with its particle.
  virtual void permute(std::span<const std::uint32_t> /*order*/) {}
  /// History that lives between steps, for checkpoints (none by default:
  /// Verlet's half-step velocities and Euler live within one step).
  virtual void save(std::ostream&) const {}
  virtual void load(std::istream&, std::size_t /*particles*/) {}
  /// Order of accuracy in dt of the trajectory.
  virtual int order() const = 0;

 protected:
  /// The calling thread's run of a loop over `count` units (blocks or particles).
  std::pair<std::size_t, std::size_t> my_range(std::size_t count) const {
    static const TeamShare equal;
    return (share_ ? *share_ : equal).mine(count);
  }

 private:
  const TeamShare* share_ = nullptr;
};

std::unique_ptr<Integrator> make_integrator(IntegratorKind kind);

/// Gear's predictor-corrector for second-order equations with six values per
/// coordinate (the coordinate and its first five derivatives), after Gear
/// (1971) as tabulated by Allen & Tildesley, Computer Simulation of Liquids
/// (1987), appendix E. The values are kept scaled, r_k = dt^k/k! d^k r/dt^k,
/// so the predictor is a Pascal-triangle sum. The corrector adds c_k * D to
/// each r_k, D = a dt^2/2 - r_2(predicted), with c = (3/16, 251/360, 1,
/// 11/18, 1/6, 1/60): c_0 = 3/16 rather than 3/20 because DEM forces depend
/// on velocities (Allen & Tildesley's note to the table). Local error
/// O(dt^6) per step for smooth forces; positions and velocities live in
/// Particles, the higher derivatives here.
class GearPC5 final : public Integrator {
 public:
  static constexpr std::array<double, 6> kCorrector{3.0 / 16.0, 251.0 / 360.0, 1.0,
                                                    11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0};
  void prepare_step(const Particles& p, double dt) override;
  void predict(Particles& p, double dt, bool rotation) override;
  void correct(Particles& p, double dt, bool rotation) override;
  void predict_some(Particles& p, double dt, bool rotation, std::span<const std::uint32_t> which) override;
  void correct_some(Particles& p, double dt, bool rotation, std::span<const std::uint32_t> which) override;
  bool at_rest(std::size_t i) const override;
  void reset(const Particles& p) override;
  void permute(std::span<const std::uint32_t> order) override;
  void save(std::ostream& out) const override;
  void load(std::istream& in, std::size_t particles) override;
  int order() const override { return 5; }
  std::size_t block() const override { return kBlock; }
  /// Particles per block of the kernels (a block whose history is all zero
  /// is predicted by x += v dt alone).
  static constexpr std::size_t kBlock = 8;

  /// Sets the scaled derivatives of one coordinate (0: x, 1: y, 2: angle) of
  /// particle i from physical ones: acceleration, jerk, 4th and 5th
  /// derivatives. Without this the history starts at zero (exact for free
  /// flight, which is how DEM bodies start) and the first step after a
  /// smooth non-zero force costs an O(dt) velocity error.
  void set_derivatives(const Particles& p, std::size_t i, int coordinate, double dt,
                       const std::array<double, 4>& derivatives);

  /// Fraction of particle blocks (x, y and angle counted apart) whose
  /// history is exactly zero, which the kernels skip (see integrator.cpp).
  double quiet_fraction() const;

 private:
  void refresh_quiet();
  void rescale(double dt);
  // Scaled derivatives 2..5 of x, y and angle: d_[coordinate][k - 2][particle].
  std::array<std::array<std::vector<double>, 4>, 3> d_;
  std::array<std::vector<std::uint8_t>, 3> quiet_;  // per coordinate and block of 8: history all zero
  double dt_ = 0.0;  // dt the scaled values refer to
};

/// Velocity Verlet (kick-drift-kick). DEM forces depend on velocity, so the
/// force pass sees the velocity extrapolated to the full step,
/// v* = v(t + dt/2) + a(t) dt/2, rather than the half-step one (which would
/// make the damping, and the whole scheme, first order); the closing kick
/// starts again from v(t + dt/2).
class VelocityVerlet final : public Integrator {
 public:
  void prepare_step(const Particles& p, double dt) override;
  void predict(Particles& p, double dt, bool rotation) override;
  void correct(Particles& p, double dt, bool rotation) override;
  void predict_some(Particles& p, double dt, bool rotation, std::span<const std::uint32_t> which) override;
  void correct_some(Particles& p, double dt, bool rotation, std::span<const std::uint32_t> which) override;
  void reset(const Particles&) override {}
  int order() const override { return 2; }

 private:
  std::vector<double> hvx_, hvy_, homega_;  // half-step velocities
};

class SemiImplicitEuler final : public Integrator {
 public:
  void predict(Particles&, double, bool) override {}
  void correct(Particles& p, double dt, bool rotation) override;
  void predict_some(Particles&, double, bool, std::span<const std::uint32_t>) override {}
  void correct_some(Particles& p, double dt, bool rotation, std::span<const std::uint32_t> which) override;
  void reset(const Particles&) override {}
  int order() const override { return 1; }
};

}  // namespace polydem
