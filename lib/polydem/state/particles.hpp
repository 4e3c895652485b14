// Particles: the dynamic state of N rigid bodies, as structure-of-arrays.
//
// Positions are centroids [m], angles [rad], velocities [m/s], angular
// velocities [rad/s]; force [N] and torque [N m] are the accumulators of the
// current step. Mass [kg] and moment of inertia [kg m^2] come from the shape
// and the areal density. `shape` indexes the system's shape table, which many
// particles share. In a periodic box image_x/y count the wraps, so that the
// unwrapped position is x + image_x * Lx.
//
// A particle's index is its storage slot. The System may reorder the slots
// (spatial sorting, for cache locality); `id` is the particle's permanent
// label: the index add_particle returned when it was added.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace polydem {

/// The particles' state, one array per quantity, indexed by slot (above).
struct Particles {
  std::vector<double> x;            ///< centroid x [m]
  std::vector<double> y;            ///< centroid y [m]
  std::vector<double> angle;        ///< orientation [rad]
  std::vector<double> vx;           ///< velocity x [m/s]
  std::vector<double> vy;           ///< velocity y [m/s]
  std::vector<double> omega;        ///< angular velocity [rad/s]
  std::vector<double> fx;           ///< force x of the current step [N]
  std::vector<double> fy;           ///< force y of the current step [N]
  std::vector<double> torque;       ///< torque of the current step [N m]
  std::vector<double> mass;         ///< [kg]
  std::vector<double> inertia;      ///< moment of inertia about the centroid [kg m^2]
  std::vector<double> inv_mass;     ///< 1 / mass [1/kg]
  std::vector<double> inv_inertia;  ///< 1 / inertia [1/(kg m^2)]
  std::vector<std::uint32_t> shape;     ///< index into the system's shapes
  std::vector<std::int32_t> image_x;    ///< periodic wraps along x (unwrapped x = x + image_x Lx)
  std::vector<std::int32_t> image_y;    ///< periodic wraps along y
  std::vector<std::uint32_t> id;        ///< permanent label (add_particle's index)

  /// The number of particles.
  std::size_t size() const { return x.size(); }

  /// Appends a particle at rest of forces, with its image counts at 0 and
  /// the next id: shape, mass [kg], inertia [kg m^2], position [m], angle
  /// [rad], velocity [m/s], angular velocity [rad/s].
  void push_back(std::uint32_t shape_index, double mass_kg, double inertia_kg_m2, double px,
                 double py, double theta, double ux, double uy, double w) {
    x.push_back(px);
    y.push_back(py);
    angle.push_back(theta);
    vx.push_back(ux);
    vy.push_back(uy);
    omega.push_back(w);
    fx.push_back(0.0);
    fy.push_back(0.0);
    torque.push_back(0.0);
    mass.push_back(mass_kg);
    inertia.push_back(inertia_kg_m2);
    inv_mass.push_back(1.0 / mass_kg);
    inv_inertia.push_back(1.0 / inertia_kg_m2);
    shape.push_back(shape_index);
    image_x.push_back(0);
    image_y.push_back(0);
    id.push_back(static_cast<std::uint32_t>(id.size()));
  }

  /// Reorders the slots: new slot k holds what old slot order[k] held.
  /// `order` must be a permutation of 0..size()-1.
  void permute(std::span<const std::uint32_t> order);
};

/// Slot i's part of a finiteness sum over particles: a NaN or an infinity
/// in its position, angle or velocities survives any sum it enters.
inline double finiteness_term(const Particles& p, std::size_t i) {
  return (p.x[i] + p.y[i]) + (p.vx[i] + p.vy[i]) + (p.angle[i] + p.omega[i]);
}

}  // namespace polydem
