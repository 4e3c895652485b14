// Disc: a circle of given radius, an exact shape of its own (not a many-gon).
#pragma once

#include <cmath>

namespace polydem {

/// A disc of given radius, centred on its body's origin.
class Disc {
 public:
  /// Throws InvalidArgument unless radius is 1e-50 to 1e50 m.
  explicit Disc(double radius);

  /// [m]
  double radius() const { return radius_; }
  /// pi r^2 [m^2]
  double area() const { return M_PI * radius_ * radius_; }
  /// Polar second moment of area about the centre, pi r^4 / 2 [m^4].
  double second_moment() const { return 0.5 * M_PI * radius_ * radius_ * radius_ * radius_; }
  /// The moment of inertia about the centre [kg m^2] at `areal_density` [kg/m^2].
  double moment_of_inertia(double areal_density) const;
  /// The radius [m].
  double bounding_radius() const { return radius_; }

 private:
  double radius_;
};

}  // namespace polydem
