// Scene and sweep files as text, before and through the TOML parser: a
// regular file of at most 4 MiB, clean UTF-8, nesting at most 8 deep, then
// toml11. Internal to polydem::scene (it needs toml11's header).
#pragma once

#include <toml.hpp>

#include <string>

namespace polydem::detail {

/// Reads a regular file of at most 4 MiB ("scene" or "sweep" names it in
/// messages); throws InvalidArgument.
std::string read_file(const std::string& path, const char* kind);

/// The text's checks, then toml11; throws InvalidArgument
/// ("ORIGIN:LINE: what is wrong").
toml::value parse_toml(const std::string& text, const std::string& origin);

}  // namespace polydem::detail
