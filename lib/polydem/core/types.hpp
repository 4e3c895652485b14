// Small value types shared by every layer: 2D vectors, rotations and poses.
//
// Units: polydem is written in SI. Lengths are metres [m], angles radians
// [rad], times seconds [s]. Geometry itself is unit-agnostic: it only needs
// lengths in one consistent unit.
#pragma once

#include <Eigen/Core>

#include <cmath>

/// polydem: discrete-element simulation of 2D granular gases of soft convex
/// polygons (SI units throughout; see the guides in the repository's docs/).
namespace polydem {

/// A 2D vector (Eigen): positions [m], velocities [m/s], forces [N].
using Vec2 = Eigen::Vector2d;

/// 2D cross product (z component of a x b).
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// a rotated by +90 degrees (counter-clockwise).
inline Vec2 perp_ccw(const Vec2& a) { return {-a.y(), a.x()}; }

/// a rotated by -90 degrees (clockwise).
inline Vec2 perp_cw(const Vec2& a) { return {a.y(), -a.x()}; }

/// A rotation stored as its cosine and sine, so that it is evaluated once.
struct Rot {
  double c = 1.0;  ///< cos(angle)
  double s = 0.0;  ///< sin(angle)

  /// The rotation by `angle` [rad], counter-clockwise.
  static Rot from_angle(double angle) { return {std::cos(angle), std::sin(angle)}; }
  /// v rotated (body frame to world frame).
  Vec2 apply(const Vec2& v) const { return {c * v.x() - s * v.y(), s * v.x() + c * v.y()}; }
  /// v rotated back (world frame to body frame).
  Vec2 apply_inverse(const Vec2& v) const { return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()}; }
  /// This rotation followed by... r: the rotation by (angle(r) - angle(this)), i.e. r in this frame.
  Rot relative(const Rot& r) const { return {c * r.c + s * r.s, c * r.s - s * r.c}; }
};

/// Where a body sits: the position of its centroid [m] and its orientation [rad].
/// A body-frame point p is at position + R(angle) p in the world.
struct Pose {
  Vec2 position = Vec2::Zero();  ///< centroid position [m]
  double angle = 0.0;            ///< orientation [rad], counter-clockwise from the world x axis

  Pose() = default;
  /// At p [m], turned by a [rad].
  Pose(const Vec2& p, double a) : position(p), angle(a) {}
  /// At (x, y) [m], turned by a [rad].
  Pose(double x, double y, double a) : position(x, y), angle(a) {}
};

/// A pose with its rotation evaluated: what the narrow phase works with, so
/// that a simulation evaluates cos and sin once per body and step, not once
/// per pair.
struct Transform {
  Vec2 position = Vec2::Zero();  ///< centroid position [m]
  Rot rotation;                  ///< orientation

  Transform() = default;
  /// At p [m], rotated by r.
  Transform(const Vec2& p, const Rot& r) : position(p), rotation(r) {}
  /// The pose with its rotation evaluated.
  explicit Transform(const Pose& pose) : position(pose.position), rotation(Rot::from_angle(pose.angle)) {}
};

}  // namespace polydem
