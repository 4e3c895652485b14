// What a contact law says about itself: its parameters with their units and
// allowed ranges (one check, one message, whether the law comes from a scene
// file or from code), and what the time-step advice needs to know of the
// bodies it acts between.
#pragma once

#include "polydem/integrate/time_step.hpp"

#include <cmath>
#include <span>
#include <string>

namespace polydem {

/// One parameter of a law, with the range it must lie in.
struct LawParameter {
  const char* name = "";  ///< as in scene files: "k_n", "gamma_n", "rho", ...
  const char* unit = "";  ///< SI: "N/m^2", "1/s", "" for a pure number
  double value = 0.0;      ///< the parameter's value, in `unit`
  double low = 0.0;        ///< smallest allowed value
  double high = INFINITY;  ///< largest allowed value (infinity: any finite value)
  bool low_open = false;   ///< low itself is not allowed (a value must be > low)

  /// Whether the value is finite and in the range.
  bool allowed() const {
    return std::isfinite(value) && (low_open ? value > low : value >= low) && value <= high;
  }
  /// The range in words: "0 to 1e9 1/s", "finite and > 0 N/m^2".
  std::string range() const;
};

/// Throws InvalidArgument("<where><name> = <value> is out of range; allowed:
/// <range>") for the first parameter out of its range.
void check_parameters(std::span<const LawParameter> parameters, const std::string& where);

/// What time-step advice needs of the bodies a law acts between.
struct LawContext {
  double lightest_mass = 0.0;  ///< [kg]
  double heaviest_mass = 0.0;  ///< [kg]
  double longest_edge = 0.0;   ///< longest polygon edge, or disc diameter [m]
  double peak_speed = 1.0;     ///< largest expected impact speed [m/s]
  /// The lightest pair's reduced mass [kg].
  double lightest_pair_mass() const { return 0.5 * lightest_mass; }
};

}  // namespace polydem
