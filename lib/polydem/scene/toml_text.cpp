#include "polydem/scene/toml_text.hpp"

#include "polydem/core/error.hpp"
#include "polydem/core/text.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace polydem::detail {

namespace {

// TOML files must be UTF-8 (TOML 1.0) without control characters other than
// tab and line ends. Checked before toml11 sees the text: Debian's toml11
// 3.7.1 reads past its buffer on invalid UTF-8 in a literal string
// (toml11 issue #199, fixed upstream by pull request #208), which the scene
// fuzzer found.
void require_clean_utf8(const std::string& text, const std::string& origin) {
  std::size_t at = 0;
  const std::string why = text_problem(text, true, &at);
  if (why.empty()) return;
  const std::size_t line = 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  throw InvalidArgument(origin + ":" + std::to_string(line) + ": " + why + " (scene files are UTF-8 text)");
}

// toml11 parses nested arrays and inline tables by recursion, so text nested
// thousands deep overflows the stack. No scene or sweep needs more than 3
// levels (vertices = [[x, y], ...]); deeper text is refused before parsing.
// Brackets inside strings and comments do not count.
constexpr int kMaxNesting = 8;
constexpr std::size_t kMaxFileBytes = std::size_t{4} << 20;

void require_shallow(const std::string& text, const std::string& origin) {
  if (text.size() > kMaxFileBytes)
    throw InvalidArgument(origin + ": " + std::to_string(text.size()) + " bytes; scene and sweep files are refused above " +
                          std::to_string(kMaxFileBytes >> 20) + " MiB");
  int depth = 0;
  std::size_t line = 1;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '\n') ++line;
    if (c == '#') {  // a comment, to the end of the line
      while (k + 1 < text.size() && text[k + 1] != '\n') ++k;
    } else if (c == '"' || c == '\'') {
      const bool multi = text.compare(k, 3, std::string(3, c)) == 0;
      const bool escapes = c == '"';
      k += multi ? 3 : 1;
      for (; k < text.size(); ++k) {
        if (text[k] == '\n') {
          ++line;
          if (!multi) break;  // an unterminated string: the parser says so
        }
        if (escapes && text[k] == '\\') {
          if (k + 1 < text.size() && text[k + 1] == '\n') ++line;
          ++k;
          continue;
        }
        if (text[k] == c && (!multi || text.compare(k, 3, std::string(3, c)) == 0)) {
          if (multi) {
            k += 2;
            while (k + 1 < text.size() && text[k + 1] == c) ++k;  // """"" ends with quotes inside
          }
          break;
        }
      }
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxNesting)
        throw InvalidArgument(origin + ":" + std::to_string(line) + ": arrays and inline tables are nested more than " +
                              std::to_string(kMaxNesting) + " deep; a scene needs at most 3 (vertices = [[x, y], ...])");
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

// toml11 3.7.1 scans a value's whole line once per value (its comments), so
// a line of n values costs n times its length: 200000 seeds on one line took
// two minutes. Long lines are refused; the same values over several lines
// parse at once.
constexpr std::size_t kMaxLineBytes = 16384;

void require_short_lines(const std::string& text, const std::string& origin) {
  std::size_t line = 1, start = 0;
  for (std::size_t k = 0; k <= text.size(); ++k) {
    if (k < text.size() && text[k] != '\n') continue;
    if (k - start > kMaxLineBytes)
      throw InvalidArgument(origin + ":" + std::to_string(line) + ": the line is " + std::to_string(k - start) +
                            " bytes long; lines are at most " + std::to_string(kMaxLineBytes) +
                            " bytes (break a long array over several lines)");
    ++line;
    start = k + 1;
  }
}

}  // namespace

// The checks, then toml11.
toml::value parse_toml(const std::string& text, const std::string& origin) {
  require_clean_utf8(text, origin);
  require_shallow(text, origin);
  require_short_lines(text, origin);
  // Windows line ends (TOML allows CRLF; toml11 3.7.1 refuses one after a
  // table header), and a CR that ends the text: read as LF, which keeps
  // every line number.
  std::string lf;
  lf.reserve(text.size());
  for (std::size_t k = 0; k < text.size(); ++k)
    if (!(text[k] == '\r' && (k + 1 == text.size() || text[k + 1] == '\n'))) lf += text[k];
  try {
    std::istringstream in(lf);
    return toml::parse(in, origin);
  } catch (const std::exception& e) {
    throw InvalidArgument(origin + ": not valid TOML: " + e.what());
  }
}

// A regular file of at most kMaxFileBytes (a device, a pipe or a folder is
// refused: /dev/zero would never end).
std::string read_file(const std::string& path, const char* kind) { return read_text_file(path, kind, kMaxFileBytes); }


}  // namespace polydem::detail
