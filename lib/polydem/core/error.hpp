// The error types polydem throws. Every message says what was wrong and what is
// allowed, so that a user can fix the input without reading the source.
#pragma once

#include <stdexcept>
#include <string>

namespace polydem {

/// A caller passed an argument outside what the function accepts.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Throws InvalidArgument("<where>: <what>") unless ok.
inline void require(bool ok, const std::string& where, const std::string& what) {
  if (!ok) throw InvalidArgument(where + ": " + what);
}
/// The same for fixed texts, with no string built unless it throws (for
/// checks on paths taken at every step).
inline void require(bool ok, const char* where, const char* what) {
  if (!ok) throw InvalidArgument(std::string(where) + ": " + what);
}

/// Shortest round-trip text of a double, for messages.
std::string format_number(double x);

/// A double to `digits` significant digits (printf's %g): 3 for an estimate
/// in a message, 17 for every bit in a table.
std::string format_significant(double x, int digits);

}  // namespace polydem
