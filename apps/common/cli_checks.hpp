// Command-line validators with short messages (CLI11's own range checks
// print the largest double as their upper bound).
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <string>

namespace polydem::cli {

inline double parse_finite(const std::string& s, bool& ok) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  ok = !s.empty() && end == s.c_str() + s.size() && std::isfinite(v);
  return v;
}

inline const CLI::Validator positive(
    [](std::string& s) {
      bool ok;
      const double v = parse_finite(s, ok);
      return ok && v > 0.0 ? std::string() : "'" + s + "' must be a finite number > 0";
    },
    "> 0", "positive");

inline const CLI::Validator non_negative(
    [](std::string& s) {
      bool ok;
      const double v = parse_finite(s, ok);
      return ok && v >= 0.0 ? std::string() : "'" + s + "' must be a finite number >= 0";
    },
    ">= 0", "non_negative");

}  // namespace polydem::cli
