#include "polydem/core/text.hpp"

#include "polydem/core/error.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace polydem {

std::string text_problem(std::string_view text, bool line_breaks, std::size_t* offset) {
  auto bad = [&](std::size_t at, const char* what) {
    char b[96];
    std::snprintf(b, sizeof b, "byte 0x%02X at offset %zu %s", static_cast<unsigned char>(text[at]), at, what);
    if (offset) *offset = at;
    return std::string(b);
  };
  for (std::size_t k = 0; k < text.size();) {
    const auto c = static_cast<unsigned char>(text[k]);
    if (c < 0x80) {
      const bool allowed_break = line_breaks && (c == '\t' || c == '\n' || c == '\r');
      if ((c < 0x20 && !allowed_break) || c == 0x7f) return bad(k, "is a control character");
      ++k;
      continue;
    }
    int len = 0;
    std::uint32_t cp = 0;
    if ((c & 0xe0) == 0xc0) { len = 2; cp = c & 0x1f; }
    else if ((c & 0xf0) == 0xe0) { len = 3; cp = c & 0x0f; }
    else if ((c & 0xf8) == 0xf0) { len = 4; cp = c & 0x07; }
    else return bad(k, "is not valid UTF-8");
    if (k + static_cast<std::size_t>(len) > text.size()) return bad(k, "starts a truncated UTF-8 sequence");
    for (int m = 1; m < len; ++m) {
      const auto d = static_cast<unsigned char>(text[k + static_cast<std::size_t>(m)]);
      if ((d & 0xc0) != 0x80) return bad(k, "starts an invalid UTF-8 sequence");
      cp = (cp << 6) | (d & 0x3f);
    }
    const std::uint32_t min[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min[len] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return bad(k, "starts an overlong or invalid code point");
    // C1 control characters (U+0080-U+009F) are control characters too.
    if (!line_breaks && cp >= 0x80 && cp <= 0x9f) return bad(k, "is a control character (C1)");
    k += static_cast<std::size_t>(len);
  }
  return "";
}

std::string printable(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return out;
}

std::string read_text_file(const std::string& path, const std::string& kind, std::size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status))
    throw InvalidArgument(path + ": cannot open the " + kind + " file (no such file)");
  if (!std::filesystem::is_regular_file(status))
    throw InvalidArgument(path + ": is not a regular file (a folder, device or pipe); give a " + kind + " file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InvalidArgument(path + ": cannot open the " + kind + " file");
  // In chunks, so that a huge file is refused after max_bytes + 1 bytes
  // (and a /proc file, whose size reads 0, is read whole).
  std::string text;
  char chunk[1 << 16];
  while (f.read(chunk, sizeof chunk), f.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(f.gcount()));
    if (text.size() > max_bytes)
      throw InvalidArgument(path + ": more than " + std::to_string(max_bytes >> 20) + " MiB; " + kind +
                            " files are refused above that");
  }
  return text;
}

}  // namespace polydem
