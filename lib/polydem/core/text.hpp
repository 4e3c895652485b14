// Checks of user text (names, file contents): valid UTF-8, no control
// characters. Used wherever a string from a user is stored, written into a
// file of another format, or printed.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace polydem {

/// Why `text` is not clean UTF-8 ("byte 0x0A at offset 3 is a control
/// character", ...), or "" when it is. `line_breaks` allows tab, LF and CR
/// (file contents); otherwise every control character is refused (names).
/// `offset` (may be null) receives the offending byte's offset.
std::string text_problem(std::string_view text, bool line_breaks, std::size_t* offset = nullptr);

/// `text` with each control character replaced by '?': for messages.
std::string printable(std::string_view text);

/// The contents of a regular file of at most `max_bytes` bytes; `kind`
/// ("scene", "state", ...) names it in messages. Throws InvalidArgument
/// ("PATH: cannot open the scene file (no such file)", "PATH: is not a
/// regular file ...", "PATH: more than N MiB; ..."): devices, pipes and
/// huge files are refused before they are read.
std::string read_text_file(const std::string& path, const std::string& kind, std::size_t max_bytes);

}  // namespace polydem
