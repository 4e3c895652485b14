// Integrators: advance Particles by one step around one force evaluation.
//
// Each step is prepare_step (serial) -> predict -> (the caller computes the
// forces) -> correct, for a Selection of the particles: a run of slots
// (brute force; a team's threads each take their own run, whole blocks of
// block() particles but for the last) or a list of slots (activity-aware
// stepping: the awake particles). Every particle is updated on its own from
// its own data, so several threads may predict or correct disjoint
// selections at once and the results do not depend on how the particles
// were split; an integrator knows nothing of threads. Translation and, when
// `rotation` is on, the angle are integrated; with it off, angles and
// angular velocities are left untouched.
#pragma once

#include "polydem/state/particles.hpp"

#include <array>
#include <iosfwd>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace polydem {

/// The time-stepping schemes.
enum class IntegratorKind : std::uint8_t {
  gear_pc5,             ///< Gear 5th-order predictor-corrector (paper section 2)
  velocity_verlet,      ///< kick-drift-kick, second order, symplectic
  semi_implicit_euler,  ///< v += a dt, then x += v dt; first order, symplectic
};

/// Its name ("gear_pc5", ...).
const char* to_string(IntegratorKind k);
/// Its short name as scene files and the programs' options write it:
/// "gear", "verlet", "euler".
const char* short_name(IntegratorKind k);
/// The scheme of a short name; empty for any other text.
std::optional<IntegratorKind> integrator_named(std::string_view name);

/// The particles a stage works on: the slots [begin, end), or the listed ones.
struct Selection {
  std::size_t begin = 0;                ///< first slot of the run (when list is not used)
  std::size_t end = 0;                  ///< one past the run's last slot
  std::span<const std::uint32_t> list;  ///< listed slots, ascending
  bool listed = false;                  ///< the list is used, not the run
  /// The slots [begin, end).
  static Selection run(std::size_t begin, std::size_t end) { return {begin, end, {}, false}; }
  /// The listed slots (ascending).
  static Selection of(std::span<const std::uint32_t> slots) { return {0, 0, slots, true}; }
  /// The number of particles selected.
  std::size_t size() const { return listed ? list.size() : end - begin; }
};

/// A time-stepping scheme: predict() before the forces of a step, correct()
/// after them; per-particle history (if any) lives in the integrator.
class Integrator {
 public:
  virtual ~Integrator() = default;
  /// The serial part of a step of dt [s], before any predict of the step:
  /// sizes the scheme's scratch and rescales its history to dt. `listed`:
  /// this step's selections are lists.
  virtual void prepare_step(const Particles& p, double dt, bool listed) = 0;
  /// Moves positions (and velocities) to the state the forces are evaluated at.
  virtual void predict(Particles& p, const Selection& which, double dt, bool rotation) = 0;
  /// Uses the forces (fx, fy, torque) evaluated at the predicted state.
  virtual void correct(Particles& p, const Selection& which, double dt, bool rotation) = 0;
  /// Called once before the first step, with the forces at the starting
  /// positions in p: schemes that carry higher derivatives start them from
  /// those forces (the first step then has no O(dt) start-up error).
  virtual void initialize(const Particles& /*p*/, double /*dt*/, bool /*rotation*/) {}
  /// Runs of a selection should hold whole blocks of this many particles.
  virtual std::size_t block() const { return 1; }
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
  /// Reads what save() wrote, for `particles` particles.
  virtual void load(std::istream&, std::size_t /*particles*/) {}
  /// Order of accuracy in dt of the trajectory.
  virtual int order() const = 0;
  /// Its per-particle arrays, history and the values a step keeps between
  /// predict and correct, in a fixed order: f(array) for each (the layer
  /// that moves particles between processes packs them; none by default).
  virtual void for_each_slot_array(const std::function<void(std::vector<double>&)>& /*f*/) {}
  /// Entries of those arrays were written from outside: slot i's, or any
  /// (i = SIZE_MAX; the arrays may also have changed length).
  virtual void slots_changed(std::size_t /*i*/) {}

  /// A whole step's two halves for every particle, on the calling thread.
  void predict(Particles& p, double dt, bool rotation) {
    prepare_step(p, dt, false);
    predict(p, Selection::run(0, p.size()), dt, rotation);
  }
  /// The correct half for every particle.
  void correct(Particles& p, double dt, bool rotation) { correct(p, Selection::run(0, p.size()), dt, rotation); }
};

/// A new integrator of that kind.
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
  /// The corrector's coefficients c_0 .. c_5 (above).
  static constexpr std::array<double, 6> kCorrector{3.0 / 16.0, 251.0 / 360.0, 1.0,
                                                    11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0};
  using Integrator::correct;
  using Integrator::predict;
  void prepare_step(const Particles& p, double dt, bool listed) override;
  void predict(Particles& p, const Selection& which, double dt, bool rotation) override;
  void correct(Particles& p, const Selection& which, double dt, bool rotation) override;
  /// Sets each particle's acceleration (scaled r_2) from its force.
  void initialize(const Particles& p, double dt, bool rotation) override;
  bool at_rest(std::size_t i) const override;
  void reset(const Particles& p) override;
  void permute(std::span<const std::uint32_t> order) override;
  void save(std::ostream& out) const override;
  void load(std::istream& in, std::size_t particles) override;
  int order() const override { return 5; }
  void for_each_slot_array(const std::function<void(std::vector<double>&)>& f) override;
  void slots_changed(std::size_t i) override;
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
  bool quiet_stale_ = false;  // listed steps ran since the flags were last right
  double dt_ = 0.0;  // dt the scaled values refer to
};

/// Velocity Verlet (kick-drift-kick). DEM forces depend on velocity, so the
/// force pass sees the velocity extrapolated to the full step,
/// v* = v(t + dt/2) + a(t) dt/2, rather than the half-step one (which would
/// make the damping, and the whole scheme, first order); the closing kick
/// starts again from v(t + dt/2).
class VelocityVerlet final : public Integrator {
 public:
  using Integrator::correct;
  using Integrator::predict;
  void prepare_step(const Particles& p, double dt, bool listed) override;
  void predict(Particles& p, const Selection& which, double dt, bool rotation) override;
  void correct(Particles& p, const Selection& which, double dt, bool rotation) override;
  void reset(const Particles&) override {}
  int order() const override { return 2; }
  /// Mid-step (a reorder of slots between processes' hand-overs) the
  /// half-step velocities follow their particles.
  void permute(std::span<const std::uint32_t> order) override;
  /// The half-step velocities (a step's, from predict to correct).
  void for_each_slot_array(const std::function<void(std::vector<double>&)>& f) override {
    f(hvx_);
    f(hvy_);
    f(homega_);
  }

 private:
  std::vector<double> hvx_, hvy_, homega_;  // half-step velocities
};

/// Semi-implicit (symplectic) Euler: v += a dt, then x += v dt, all in correct().
class SemiImplicitEuler final : public Integrator {
 public:
  using Integrator::correct;
  using Integrator::predict;
  void prepare_step(const Particles&, double, bool) override {}
  void predict(Particles&, const Selection&, double, bool) override {}
  void correct(Particles& p, const Selection& which, double dt, bool rotation) override;
  void reset(const Particles&) override {}
  int order() const override { return 1; }
};

}  // namespace polydem
