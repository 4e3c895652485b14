// Command-line validators with short messages (CLI11's own range checks
// print the largest double as their upper bound).
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <initializer_list>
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

/// For options that take comma-separated lists: "" or a message naming
/// the first whose value has an empty item ("1,,2", ",1", "1,"), which
/// CLI11 would skip without a word.
inline std::string empty_list_item(int argc, const char* const* argv, std::initializer_list<std::string> options) {
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    for (const std::string& o : options) {
      std::string value;
      if (a == o && k + 1 < argc) value = argv[k + 1];
      else if (a.rfind(o + "=", 0) == 0) value = a.substr(o.size() + 1);
      else continue;
      if (value.empty()) continue;  // CLI11 says what is missing
      if (value.find(",,") != std::string::npos || value.front() == ',' || value.back() == ',')
        return o + ": '" + value + "' has an empty item; give values separated by single commas (e.g. 1,10,100)";
    }
  }
  return "";
}

}  // namespace polydem::cli
