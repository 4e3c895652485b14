// ContactGeometry: what the narrow phase tells the force laws about one
// overlapping pair (i, j). Pure geometry: no velocities, no forces.
#pragma once

#include "polydem/core/types.hpp"

#include <cstdint>
#include <ostream>

namespace polydem {

/// Where the normal came from (paper fig. 1a and its documented fallbacks).
enum class NormalSource : std::uint8_t {
  none,         ///< no contact
  chord,        ///< perpendicular to the chord (the regular case)
  center_line,  ///< chord undefined: along the line from centre i to centre j
  body_axis,    ///< chord and centre line undefined: body i's x axis
};

/// Its name ("chord", ...).
inline const char* to_string(NormalSource s) {
  switch (s) {
    case NormalSource::none: return "none";
    case NormalSource::chord: return "chord";
    case NormalSource::center_line: return "center_line";
    case NormalSource::body_axis: return "body_axis";
  }
  return "?";
}
/// Writes its name.
inline std::ostream& operator<<(std::ostream& os, NormalSource s) { return os << to_string(s); }

/// The overlap of two bodies as the contact laws see it (the narrow phase's result).
struct ContactGeometry {
  bool touching = false;  ///< the bodies overlap (area > 0 for polygons, depth > 0 for discs)
  double area = 0.0;      ///< overlap area [m^2] (0 where not computed: see the pair's function)
  double depth = 0.0;     ///< largest thickness of the overlap along the normal [m]
  Vec2 normal = Vec2(1.0, 0.0);   ///< unit normal, pointing from body i towards body j
  Vec2 tangent = Vec2(0.0, 1.0);  ///< unit tangent, the normal turned +90 degrees
  Vec2 arm_i = Vec2::Zero();      ///< contact point minus centroid i [m] (world axes)
  Vec2 arm_j = Vec2::Zero();      ///< contact point minus centroid j [m] (world axes)
  double chord_length = 0.0;      ///< length of the chord (crossing points joined) [m]
  int crossings = 0;              ///< boundary crossing points found
  NormalSource normal_source = NormalSource::none;  ///< what defined the normal
  /// Not touching: a lower bound [m] on the distance between the bodies
  /// (0 where the narrow phase did not establish one). The force pass uses
  /// it to pass over a pair until its bodies can have closed the gap.
  double gap = 0.0;

  /// The contact point in the world [m], given centroid i's position.
  Vec2 point(const Vec2& position_i) const { return position_i + arm_i; }
};

/// The same contact seen from j: normal and tangent reversed, arms swapped.
inline ContactGeometry flipped(const ContactGeometry& c) {
  ContactGeometry f = c;
  f.normal = -c.normal;
  f.tangent = -c.tangent;
  f.arm_i = c.arm_j;
  f.arm_j = c.arm_i;
  return f;
}

}  // namespace polydem
