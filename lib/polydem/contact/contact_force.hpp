// The force of one contact, from its geometry and the relative velocity of
// the two material points: the normal law, the tangential law with its
// spring, the torques and the terms the guards and statistics need. Written
// once, for particle pairs and for particles against walls alike (a wall is
// body j: immobile, of infinite mass).
#pragma once

#include "polydem/core/types.hpp"
#include "polydem/geometry/contact_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace polydem {

/// What one touching contact contributes.
struct ContactResult {
  Vec2 force = Vec2::Zero();  ///< on body j [N] (body i receives -force)
  double torque_i = 0.0;        ///< on body i [N m] (0 without rotation)
  double torque_j = 0.0;        ///< on body j [N m] (0 without rotation)
  double elastic_bound = 0.0;   ///< |elastic force| x depth [J]: bounds the elastic energy stored
  double elastic_energy = 0.0;  ///< stored elastic energy [J] (laws with a potential; else 0)
  double depth_ratio = 0.0;     ///< depth / size of the smaller body (square root of its area)
  bool sliding = false;         ///< at the Coulomb cap
  bool started = false;         ///< began touching in this pass (set by the caller)
};

/// The contact's result. `vrel` is the velocity of j's material point at the
/// contact minus i's [m/s]; `m_eff` the reduced mass [kg] (a wall: i's mass);
/// `spring` the tangential law's history for this contact, advanced here;
/// `smaller_size` the square root of the smaller body's area [m].
template <class Normal, class Tangential>
ContactResult contact_force(const typename Normal::Params& np, const typename Tangential::Params& tp,
                            const ContactGeometry& g, double m_eff, const Vec2& vrel, double& spring, double dt,
                            bool rotation, double smaller_size) {
  static_assert(Tangential::history_doubles >= 0 && Tangential::history_doubles <= 1,
                "a contact keeps one double of tangential history (CandidatePair::spring)");
  ContactResult out;
  const double fn = Normal::force(np, g, m_eff, vrel.dot(g.normal));
  out.elastic_bound = std::abs(Normal::elastic(np, g)) * g.depth;
  out.depth_ratio = g.depth / smaller_size;
  if constexpr (Normal::has_potential) out.elastic_energy = Normal::potential(np, g);
  Vec2 f = fn * g.normal;  // on j
  if constexpr (Tangential::history_doubles > 0) {
    f += Tangential::force(tp, spring, vrel.dot(g.tangent), dt, m_eff, fn, out.sliding) * g.tangent;
  }
  out.force = f;
  if (rotation) {
    out.torque_i = -cross(g.arm_i, f);
    out.torque_j = cross(g.arm_j, f);
  }
  return out;
}

}  // namespace polydem
